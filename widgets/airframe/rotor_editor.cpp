#include "widgets/airframe/rotor_editor.h"

#include <QAction>
#include <QCheckBox>
#include <QHeaderView>
#include <QItemSelectionModel>
#include <QScrollBar>
#include <QSplitter>
#include <QTableView>
#include <QToolBar>
#include <QVBoxLayout>

#include "studio/document.h"
#include "widgets/airframe/airframe_dialogs.h"
#include "widgets/airframe/rotor_layout_view.h"
#include "widgets/airframe/rotor_table_model.h"

namespace mavrisk::widgets {

RotorEditor::RotorEditor(studio::Document* document, QWidget* parent) : QWidget(parent), document_(document) {
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    auto* bar = new QToolBar(tr("Rotor tools"));
    bar->setToolButtonStyle(Qt::ToolButtonTextOnly);
    layout->addWidget(bar);

    auto* splitter = new QSplitter(Qt::Horizontal);
    layout_ = new RotorLayoutView(document);
    table_ = new QTableView;
    model_ = new RotorTableModel(document, this);
    table_->setModel(model_);
    table_->setSelectionBehavior(QAbstractItemView::SelectRows);
    table_->setSelectionMode(QAbstractItemView::SingleSelection);
    table_->verticalHeader()->hide();
    table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    table_->setEditTriggers(QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed |
                            QAbstractItemView::AnyKeyPressed);
    table_->setToolTip(tr("Double-click a cell to edit it; units are in the headers."));
    splitter->addWidget(layout_);
    splitter->addWidget(table_);
    // The table is as wide as its columns (no column hidden behind a scroll bar); the layout view
    // takes what is left and any extra width.
    splitter->setStretchFactor(0, 1);
    splitter->setStretchFactor(1, 0);
    splitter->setCollapsible(1, false);
    auto fitTable = [this] {
        const QHeaderView* h = table_->horizontalHeader();
        int width = 2 * table_->frameWidth();
        for (int c = 0; c < h->count(); ++c)
            if (!h->isSectionHidden(c)) width += h->sectionSize(c);
        if (table_->verticalScrollBar()->isVisible()) width += table_->verticalScrollBar()->sizeHint().width();
        table_->setMinimumWidth(width);
    };
    connect(table_->horizontalHeader(), &QHeaderView::sectionResized, this, fitTable);
    connect(table_->horizontalHeader(), &QHeaderView::geometriesChanged, this, fitTable);
    layout->addWidget(splitter);

    addAction_ = bar->addAction(tr("Add rotor"), this, [this] {
        const Airframe& a = document_->airframe();
        Rotor r = a.rotors.empty() ? Rotor{} : a.rotors.back();
        // Mirror the last rotor through the centre: a free spot on symmetric frames.
        r.position_m = -r.position_m;
        r.position_m.z() = a.rotors.empty() ? 0 : a.rotors.back().position_m.z();
        if (!a.rotors.empty()) r.spin = a.rotors.back().spin == Spin::CW ? Spin::CCW : Spin::CW;
        r.capacity = 1;
        r.coaxialEfficiency = 1;  // a new rotor runs in free air
        document_->addRotor(r);
    });
    addAction_->setToolTip(tr("Add a rotor (copy of the last one, opposite spin); drag it where it belongs"));
    removeAction_ = bar->addAction(tr("Remove rotor"), this, [this] {
        if (selectedRotor() >= 0) document_->removeRotor(selectedRotor());
    });
    removeAction_->setToolTip(tr("Remove the selected rotor"));
    bar->addAction(tr("Flip spin"), this,
                   [this] {
                       if (selectedRotor() >= 0) document_->flipSpin(selectedRotor());
                   })
        ->setToolTip(tr("Flip the selected rotor between CW (N) and CCW (P) (or double-click it)"));
    bar->addAction(tr("Fail / restore"), this,
                   [this] {
                       const int i = selectedRotor();
                       if (i >= 0)
                           document_->setRotorCapacity(i, document_->airframe().rotors[i].capacity > 0 ? 0.0 : 1.0);
                   })
        ->setToolTip(tr("Set the selected rotor's capacity to 0 % (failed) or back to 100 %"));
    bar->addSeparator();
    symmetricAction_ = bar->addAction(tr("Symmetric frame…"), this, &RotorEditor::editSymmetricFrame);
    symmetricAction_->setToolTip(
        tr("Replace the rotors by the paper's symmetric frame: 2n rotors, arm length l [m], spin string"));
    bar->addSeparator();
    auto* snap = new QCheckBox(tr("Snap (1 cm, 15°)"));
    snap->setToolTip(tr("While dragging, round the radius to 0.01 m and the angle to 15°"));
    connect(snap, &QCheckBox::toggled, layout_, &RotorLayoutView::setSnapping);
    bar->addWidget(snap);

    // Selection sync: layout -> table, table -> layout.
    connect(layout_, &RotorLayoutView::selectedRotorChanged, this, [this](int rotor) {
        QSignalBlocker block(table_->selectionModel());
        if (rotor < 0)
            table_->clearSelection();
        else
            table_->selectRow(rotor);
    });
    connect(table_->selectionModel(), &QItemSelectionModel::selectionChanged, this, [this] {
        const QModelIndexList rows = table_->selectionModel()->selectedRows();
        layout_->setSelectedRotor(rows.isEmpty() ? -1 : rows.front().row());
    });
}

int RotorEditor::selectedRotor() const { return layout_->selectedRotor(); }

void RotorEditor::editSymmetricFrame() {
    SymmetricFrameDialog dialog(document_->airframe(), this);
    if (dialog.exec() == QDialog::Accepted) document_->applySymmetricFrame(dialog.spec());
}

}  // namespace mavrisk::widgets
