#pragma once
// The painted campaign figure of one plan: its survival map (x = fault time [s], y = fault mode, a
// cell per flight coloured survived / degraded / crashed) beside its readiness map over the same
// axes (the signed margin of the planned wrench to each mode's admissible set, the colours of the
// Fault readiness dock), with a legend naming the outcomes and the margin colours. QPainter only,
// so the report draws the same figure without GL.
#include <QColor>
#include <QFont>
#include <QImage>
#include <QPointF>
#include <QRectF>
#include <QSize>
#include <QString>
#include <memory>
#include <optional>
#include <vector>

#include "core/base/progress.h"
#include "core/campaign/campaign.h"
#include "core/project/campaign_json.h"
#include "core/project/project.h"

class QChart;
class QPainter;

namespace mavrisk::widgets {

// The colour of a flight's outcome in the survival map and its legend.
QColor campaignOutcomeColour(campaign::Outcome outcome);

// What the figure shows: the stored campaign and, per plan, the readiness margins of its plan in
// the project's stored design for the campaign's modes.
struct CampaignMapData {
    std::shared_ptr<const campaign::StoredCampaign> campaign;
    bool current = true;  // the campaign was flown on the project as it is now
    // Per plan (campaign order): the plan's sample times [s] and margins [sample][mode] [N, N m];
    // both empty when the stored design has no plan of that name.
    std::vector<std::vector<double>> sampleTimes;
    std::vector<std::vector<std::vector<double>>> margins;
};
// Computes the margins (an admissible set per mode: run it off the GUI thread). Empty data when the
// project has no campaign.
CampaignMapData campaignMapData(const Project& project, ProgressSink* progress = nullptr);

// Where one plan's figure puts its two plots inside `area` (the hit test and the painting agree).
struct CampaignPlanLayout {
    QRectF survival, readiness;  // the plot areas (cells only)
    int modes = 0;
    double duration_s = 0;
    double rowHeight() const { return modes > 0 ? survival.height() / modes : 0; }
};
// The height a plan's figure needs at `width` for `modes` rows, in pixels.
int campaignPlanHeight(int modes, int fontPx);
CampaignPlanLayout campaignPlanLayout(const CampaignMapData& data, int plan, const QRectF& area, int fontPx);

// One line, rich text, for the views that show readiness: in how many flights of the stored campaign
// the readiness prediction and the flight disagree, of plan `planner` (empty: every plan), why (a
// linearised design flown on the exact rotors) and a link ("guide") to the user guide's Campaign
// section. Empty when they agree or no campaign is stored.
QString predictionDisagreementText(const Project& project, const QString& planner = {});

// The two header lines of plan `plan`'s figure as drawn in an area `width` pixels wide: the text and
// its font (at most `fontPx`, smaller where the line would not fit: a stale campaign's title was cut
// at "stale: the").
struct CampaignHeaderLine {
    QString text;
    QFont font;
};
std::vector<CampaignHeaderLine> campaignPlanHeader(const CampaignMapData& data, int plan, double width, int fontPx);

// Paints plan `plan` (title with the survival fraction and interval, the two maps, axes with units,
// the legend) into `area`.
void paintCampaignPlan(QPainter& painter, const CampaignMapData& data, int plan, const QRectF& area, int fontPx);
// The figure as an image of `width` pixels (its own height).
QImage renderCampaignPlan(const CampaignMapData& data, int plan, int width, int fontPx = 15);

// The flight (index into the campaign's flights) whose survival cell holds `pos`, if any.
std::optional<std::size_t> campaignFlightAt(const CampaignMapData& data, int plan, const QRectF& area, int fontPx,
                                            const QPointF& pos);
// The centre of flight `index`'s survival cell (grid) or dot (Monte Carlo).
QPointF campaignFlightCentre(const CampaignMapData& data, int plan, const QRectF& area, int fontPx, std::size_t index);

// Survival against wind speed of a campaign with a wind sweep (null without one): per plan and
// turbulence level a line of the survival [%] per wind class (x: the speed, or a Monte Carlo bin's
// centre [m/s]) named by the plan ("RIP"; "RIP, light" when the sweep has several levels), and its
// Wilson 95 % interval as a band named "<line> 95 %"; directions pooled. The caller owns the chart.
QChart* makeWindSurvivalChart(const campaign::CampaignResult& result);
// The same chart rendered offscreen (white without a sweep); needs a QApplication.
QImage renderWindSurvivalChart(const campaign::CampaignResult& result, const QSize& size);

}  // namespace mavrisk::widgets
