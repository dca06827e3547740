#include "widgets/common/scene_band.h"

#include <vtkActor2D.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkCoordinate.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>
#include <algorithm>
#include <cmath>

#include "widgets/common/vtk_fonts.h"

namespace mavrisk::widgets {

namespace {

class BandLayoutCommand : public vtkCommand {
public:
    static BandLayoutCommand* New() { return new BandLayoutCommand; }
    void Execute(vtkObject*, unsigned long, void*) override {
        if (band) band->layout();
    }
    SceneBand* band = nullptr;
};

void styleText(vtkTextActor* text, int px) {
    text->SetTextScaleModeToNone();
    vtkTextProperty* tp = text->GetTextProperty();
    useStudioFont(tp);
    tp->SetFontSize(px);
    tp->SetColor(0.1, 0.1, 0.1);
    tp->SetJustificationToLeft();
    tp->ShadowOff();
    text->GetPositionCoordinate()->SetCoordinateSystemToViewport();
}

}  // namespace

SceneBand::SceneBand(vtkRenderer* scene, int titlePx, int legendPx)
    : scene_(scene), titlePx_(titlePx), legendPx_(legendPx) {
    renderer_ = vtkSmartPointer<vtkRenderer>::New();
    renderer_->SetBackground(0.96, 0.97, 0.98);
    renderer_->InteractiveOff();
    if (vtkRenderWindow* window = scene_->GetRenderWindow()) window->AddRenderer(renderer_);

    title_ = vtkSmartPointer<vtkTextActor>::New();
    styleText(title_, titlePx_);
    title_->GetTextProperty()->SetVerticalJustificationToTop();
    renderer_->AddViewProp(title_);

    swatches_ = vtkSmartPointer<vtkActor2D>::New();
    vtkNew<vtkPolyDataMapper2D> mapper;
    vtkNew<vtkCoordinate> coordinate;
    coordinate->SetCoordinateSystemToViewport();
    mapper->SetTransformCoordinate(coordinate);
    mapper->SetInputData(vtkSmartPointer<vtkPolyData>::New());
    mapper->SetScalarModeToUseCellData();
    swatches_->SetMapper(mapper);
    renderer_->AddViewProp(swatches_);

    auto command = vtkSmartPointer<BandLayoutCommand>::New();
    command->band = this;
    command_ = command;
    tag_ = scene_->AddObserver(vtkCommand::StartEvent, command_);
}

SceneBand::~SceneBand() {
    scene_->RemoveObserver(tag_);
    if (vtkRenderWindow* window = renderer_->GetRenderWindow()) window->RemoveRenderer(renderer_);
    scene_->SetViewport(0, 0, 1, 1);
}

void SceneBand::setTitle(const QString& title) {
    const QByteArray utf8 = vtkDrawableText(title).toUtf8();
    title_->SetInput(utf8.constData());
}

QString SceneBand::title() const { return QString::fromUtf8(title_->GetInput() ? title_->GetInput() : ""); }

void SceneBand::setBackground(double r, double g, double b) { renderer_->SetBackground(r, g, b); }

void SceneBand::setLegend(const std::vector<Entry>& entries) {
    for (auto& t : texts_) renderer_->RemoveViewProp(t);
    texts_.clear();
    for (const Entry& e : entries) {
        auto text = vtkSmartPointer<vtkTextActor>::New();
        const QByteArray utf8 = vtkDrawableText(e.text).toUtf8();
        text->SetInput(utf8.constData());
        styleText(text, legendPx_);
        text->GetTextProperty()->SetVerticalJustificationToCentered();
        renderer_->AddViewProp(text);
        texts_.push_back(text);
    }
    entries_ = entries;
}

QStringList SceneBand::legendTexts() const {
    QStringList out;
    for (const Entry& e : entries_) out << e.text;
    return out;
}

void SceneBand::layout() {
    vtkRenderWindow* window = scene_->GetRenderWindow();
    if (!window || !renderer_->GetRenderWindow()) return;
    const int W = window->GetSize()[0], H = window->GetSize()[1];
    if (W <= 0 || H <= 0) return;
    constexpr int pad = 6, swatch = 11, gap = 5, spacing = 16;
    const int rowH = legendPx_ + 6;
    double bb[4] = {0, 0, 0, 0};

    int titleW = 0, titleH = 0;
    const char* input = title_->GetInput();
    if (input && *input)  // a smaller font where a line would pass the right edge (down to 70 %)
        for (int px = titlePx_;; --px) {
            title_->GetTextProperty()->SetFontSize(px);
            title_->GetBoundingBox(renderer_, bb);
            titleW = static_cast<int>(std::ceil(bb[1] - bb[0]));
            titleH = static_cast<int>(std::ceil(bb[3] - bb[2]));
            if (titleW <= W - 2 * pad || px <= std::max(9, titlePx_ * 7 / 10)) break;
        }

    // The legend's entries in rows: each as wide as its swatch and text, a new row when the next
    // one would pass the right edge.
    const int n = static_cast<int>(texts_.size());
    std::vector<int> widths(static_cast<std::size_t>(n)), row(static_cast<std::size_t>(n)),
        x(static_cast<std::size_t>(n));
    legendTextPx_ = 0;
    int rows = 0, cursor = pad, widest = 0;
    for (int i = 0; i < n; ++i) {
        const auto k = static_cast<std::size_t>(i);
        texts_[k]->GetBoundingBox(renderer_, bb);
        widths[k] = static_cast<int>(std::ceil(bb[1] - bb[0]));
        legendTextPx_ = std::max(legendTextPx_, static_cast<int>(std::ceil(bb[3] - bb[2])));
        const int w = swatch + gap + widths[k];
        if (i == 0 || cursor + w > W - pad) {
            ++rows;
            cursor = pad;
        }
        row[k] = rows - 1;
        x[k] = cursor;
        widest = std::max(widest, cursor + w);
        cursor += w + spacing;
    }
    const int legendH = rows * rowH;
    const int bandH = titleH == 0 && n == 0
                          ? 0
                          : std::min(H / 2, pad + titleH + (n > 0 ? (titleH > 0 ? 3 : 0) + legendH : 0) + pad - 2);
    const double split = 1.0 - static_cast<double>(bandH) / H;
    renderer_->SetViewport(0, split, 1, 1);
    scene_->SetViewport(0, 0, 1, split);
    band_ = QRect(0, H - bandH, W, bandH);
    sceneViewport_ = QRect(0, 0, W, H - bandH);

    title_->GetPositionCoordinate()->SetValue(pad, bandH - pad);
    titleBox_ = QRect(pad, H - pad - titleH, titleW, titleH);

    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> polys;
    vtkNew<vtkUnsignedCharArray> colours;
    colours->SetNumberOfComponents(3);
    const int legendTop = bandH - pad - titleH - (titleH > 0 ? 3 : 0);  // in the band's pixels
    for (int i = 0; i < n; ++i) {
        const auto k = static_cast<std::size_t>(i);
        const double y = legendTop - row[k] * rowH - rowH / 2.0;
        const double x0 = x[k], s = swatch / 2.0;
        const vtkIdType ids[4] = {points->InsertNextPoint(x0, y - s, 0), points->InsertNextPoint(x0 + swatch, y - s, 0),
                                  points->InsertNextPoint(x0 + swatch, y + s, 0),
                                  points->InsertNextPoint(x0, y + s, 0)};
        polys->InsertNextCell(4, ids);
        const QColor& c = entries_[k].colour;
        const unsigned char rgb[3] = {static_cast<unsigned char>(c.red()), static_cast<unsigned char>(c.green()),
                                      static_cast<unsigned char>(c.blue())};
        colours->InsertNextTypedTuple(rgb);
        texts_[k]->GetPositionCoordinate()->SetValue(x0 + swatch + gap, y);
    }
    auto data = vtkSmartPointer<vtkPolyData>::New();
    data->SetPoints(points);
    data->SetPolys(polys);
    data->GetCellData()->SetScalars(colours);
    static_cast<vtkPolyDataMapper2D*>(swatches_->GetMapper())->SetInputData(data);
    legendBox_ = n > 0 ? QRect(pad, H - bandH + legendTop - legendH, widest - pad, legendH) : QRect();
}

}  // namespace mavrisk::widgets
