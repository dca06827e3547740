// Contingency controls shared by the Simulation and Campaign docks (contingency_choice.h).
#include "widgets/mission/contingency_choice.h"

#include <QCheckBox>
#include <QCoreApplication>

namespace mavrisk::widgets {

QCheckBox* makeKeepReadyPlanCheckBox(QWidget* parent) {
    auto* box = new QCheckBox(QCoreApplication::translate("ContingencyChoice", "keep a ready plan"), parent);
    box->setObjectName(QStringLiteral("keepReadyPlan"));
    box->setToolTip(QCoreApplication::translate(
        "ContingencyChoice",
        "At a detection while the plan is flown, keep the plan when what is left of it stays in the detected "
        "mode's admissible set on the exact wrench (it was certified for that mode); a branch only where it "
        "does not (CLI: --keep-ready-plan)"));
    box->setEnabled(false);
    return box;
}

}  // namespace mavrisk::widgets
