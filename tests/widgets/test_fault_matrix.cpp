// Fault-matrix table: rows and values as the engine computes them, summary percentages, sign
// switch, sorting and filters, selection makes the fault current, copy and CSV export.
#include <QBrush>
#include <QComboBox>
#include <QDir>
#include <QFile>
#include <QHeaderView>
#include <QLabel>
#include <QScrollBar>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTableView>
#include <QTemporaryDir>
#include <QTest>

#include "studio/document.h"
#include "tests/test_paths.h"
#include "tests/widgets/test_helpers.h"
#include "widgets/airframe/fault_matrix_view.h"
#include "widgets/airframe/fault_table_model.h"
#include "widgets/airframe/hover_section_view.h"
#include "widgets/common/style.h"

using namespace test_paths;

using namespace mavrisk;
using namespace mavrisk::widgets;
using namespace mavrisk::testing;

class TestFaultMatrix : public QObject {
    Q_OBJECT
    studio::Document doc_;
    FaultMatrixView* view_ = nullptr;
    FaultTable engine_;

private slots:
    void initTestCase() {
        doc_.openFile(projectPath("octo-ppnnppnn.json"));
        view_ = new FaultMatrixView(&doc_);
        view_->resize(1100, 500);
        view_->show();
        QVERIFY(QTest::qWaitForWindowExposed(view_));
        QVERIFY(waitForAnalysis(doc_));
        engine_ = analyzeFaultTable(doc_.airframe(), enumerateFaultCases(8, 2));
    }
    void cleanupTestCase() { delete view_; }

    void rowsAndCellsAsEngine() {
        FaultTableModel* m = view_->model();
        QCOMPARE(m->rowCount(), 37);
        QCOMPARE(m->cellText(0, FaultTableModel::FaultName), QStringLiteral("healthy"));
        QCOMPARE(m->cellText(9, FaultTableModel::FaultName), QStringLiteral("M12"));
        for (int r = 0; r < m->rowCount(); ++r) {
            const HoverAnalysis& h = engine_.cases[r];
            QCOMPARE(m->cellText(r, FaultTableModel::FaultName), QString::fromStdString(h.fault.name()));
            QCOMPARE(m->cellText(r, FaultTableModel::Class), QString::fromLatin1(hoverClassName(h.hoverClass)));
            QCOMPARE(m->cellText(r, FaultTableModel::Margin),
                     QString::number(std::abs(h.margin) < 5e-10 ? 0.0 : h.margin, 'f', 4));
            QCOMPARE(m->cellText(r, FaultTableModel::Facets).section(' ', 0, 0).toInt(), h.facets);
        }
        // Units in the headers.
        QVERIFY(m->headerText(FaultTableModel::EpT).contains("[N]"));
        QVERIFY(m->headerText(FaultTableModel::EpTauZ).contains("[N m]"));
        QVERIFY(m->headerText(FaultTableModel::Margin).contains("["));
    }

    void summaryHasPaperPercentages() {
        const QString text = view_->summaryLabel()->text();
        for (const OrderSummary& s : engine_.summary) {
            const QString expected =
                QStringLiteral("%1 unstable (%2 %)").arg(s.unstable).arg(s.percent(s.unstable), 0, 'f', 1);
            QVERIFY2(text.contains(expected), qPrintable(text + " lacks " + expected));
        }
        QVERIFY(text.contains("Order 2: 28 case(s)"));
    }

    void signSwitchFlipsResiduals() {
        FaultTableModel* m = view_->model();
        int row = -1;
        for (int r = 0; r < m->rowCount() && row < 0; ++r)
            if (engine_.cases[r].ep.norm() > 1e-6) row = r;
        QVERIFY(row > 0);
        int col = FaultTableModel::EpT;
        while (std::abs(engine_.cases[row].ep[col - FaultTableModel::EpT]) < 1e-4) ++col;
        const double eq31 = m->cellText(row, col).toDouble();
        view_->signBox()->setCurrentIndex(1);
        QCOMPARE(m->cellText(row, col).toDouble(), -eq31);
        view_->signBox()->setCurrentIndex(0);
        QCOMPARE(m->cellText(row, col).toDouble(), eq31);
    }

    void filtersByOrderClassAndRotor() {
        FaultFilterProxy* proxy = view_->proxy();
        view_->orderFilter()->setCurrentIndex(3);  // order 2
        QCOMPARE(proxy->rowCount(), 28);
        view_->orderFilter()->setCurrentIndex(0);
        view_->rotorFilter()->setValue(1);
        QCOMPARE(proxy->rowCount(), 8);  // M1 and M12..M18
        view_->rotorFilter()->setValue(0);
        int count[4] = {0, 0, 0, 0};
        for (const HoverAnalysis& h : engine_.cases) ++count[static_cast<int>(h.hoverClass)];
        QCOMPARE(count[static_cast<int>(HoverClass::Stabilizable)], 4);  // M12, M34, M56, M78
        for (HoverClass c :
             {HoverClass::Controllable, HoverClass::Marginal, HoverClass::Stabilizable, HoverClass::Unstable}) {
            view_->classFilter()->setCurrentIndex(static_cast<int>(c) + 1);
            QCOMPARE(view_->classFilter()->currentText(), QString::fromLatin1(hoverClassName(c)));
            QCOMPARE(proxy->rowCount(), count[static_cast<int>(c)]);
        }
        view_->classFilter()->setCurrentIndex(0);
        QCOMPARE(proxy->rowCount(), 37);
    }

    void sortingByMargin() {
        QTableView* t = view_->table();
        t->sortByColumn(FaultTableModel::Margin, Qt::AscendingOrder);
        double previous = -1e300;
        for (int r = 0; r < view_->proxy()->rowCount(); ++r) {
            const int source = view_->proxy()->mapToSource(view_->proxy()->index(r, 0)).row();
            QVERIFY(engine_.cases[source].margin >= previous);
            previous = engine_.cases[source].margin;
        }
        t->sortByColumn(FaultTableModel::FaultName, Qt::AscendingOrder);
        QCOMPARE(view_->proxy()->index(0, 0).data().toString(), QStringLiteral("healthy"));
    }

    void selectingARowMakesFaultCurrent() {
        QTableView* t = view_->table();
        const QModelIndex m12 = view_->proxy()->mapFromSource(view_->model()->index(9, 0));
        QTest::mouseClick(t->viewport(), Qt::LeftButton, Qt::NoModifier, t->visualRect(m12).center());
        QCOMPARE(doc_.currentFault().name(), std::string("M12"));
        QVERIFY(waitForAnalysis(doc_));
        QCOMPARE(doc_.sections()->fault.name(), std::string("M12"));
        // And the other way round: setting the fault selects its row.
        doc_.setCurrentFault(parseFaultSpec("3,4", 8));
        const int source = view_->proxy()->mapToSource(t->selectionModel()->currentIndex()).row();
        QCOMPARE(view_->model()->cellText(source, 0), QStringLiteral("M34"));
        // An edit that keeps the fault list keeps the selection.
        doc_.flipSpin(0);
        QVERIFY(waitForAnalysis(doc_));
        const int after = view_->proxy()->mapToSource(t->selectionModel()->currentIndex()).row();
        QCOMPARE(view_->model()->cellText(after, 0), QStringLiteral("M34"));
        doc_.undoStack()->undo();
        QVERIFY(waitForAnalysis(doc_));
    }

    // Filtering keeps the current fault (in the document, so in every view), selects
    // and shows its row while it is listed, shows no selection (and says so) while it is hidden, and
    // the column widths come back with the rows.
    void filteringKeepsTheCurrentFault() {
        QTableView* t = view_->table();
        view_->classFilter()->setCurrentIndex(0);
        const FaultCase m12 = parseFaultSpec("1,2", 8);
        doc_.setCurrentFault(m12);
        QVERIFY(waitForAnalysis(doc_));
        const int classWidth = t->columnWidth(FaultTableModel::Class);
        const int marginWidth = t->columnWidth(FaultTableModel::Margin);
        const int m12Row = view_->model()->rowOfFault(m12);
        const QModelIndex m12Index = view_->model()->index(m12Row, FaultTableModel::Class);
        const QString m12Class = view_->model()->data(m12Index, Qt::DisplayRole).toString();
        QSignalSpy changed(&doc_, &studio::Document::currentFaultChanged);
        int hidden = 0, shown = 0;
        for (int i = 1; i < view_->classFilter()->count(); ++i) {
            view_->classFilter()->setCurrentIndex(i);
            QCOMPARE(changed.count(), 0);
            QCOMPARE(doc_.currentFault().name(), std::string("M12"));
            const QModelIndex current = t->selectionModel()->currentIndex();
            if (view_->classFilter()->currentText() == m12Class) {
                ++shown;
                QVERIFY(current.isValid());
                QCOMPARE(view_->proxy()->mapToSource(current).row(), m12Row);
                QVERIFY(t->selectionModel()->isRowSelected(current.row()));
                QVERIFY(t->viewport()->rect().intersects(t->visualRect(current)));  // scrolled into view
            } else {
                ++hidden;
                QVERIFY(t->selectionModel()->selectedRows().isEmpty());
                QVERIFY2(view_->summaryLabel()->text().contains("M12 is hidden by the filter"),
                         qPrintable(view_->summaryLabel()->text()));
            }
        }
        QCOMPARE(shown, 1);
        QVERIFY(hidden >= 1);
        view_->classFilter()->setCurrentIndex(0);
        QCOMPARE(changed.count(), 0);
        QCOMPARE(view_->proxy()->mapToSource(t->selectionModel()->currentIndex()).row(), m12Row);
        QVERIFY(!view_->summaryLabel()->text().contains("hidden"));
        QCOMPARE(t->columnWidth(FaultTableModel::Class), classWidth);
        QCOMPARE(t->columnWidth(FaultTableModel::Margin), marginWidth);
    }

    void copyAndCsv() {
        QTableView* t = view_->table();
        t->clearSelection();
        t->selectRow(0);
        const QString text = view_->selectionAsText();
        QCOMPARE(text.count('\n'), 2);
        QVERIFY(text.startsWith("Fault\t"));
        QTemporaryDir dir;
        const QString path = dir.filePath("faults.csv");
        view_->exportCsv(path);
        QFile f(path);
        QVERIFY(f.open(QIODevice::ReadOnly));
        const QStringList lines = QString::fromUtf8(f.readAll()).split('\n', Qt::SkipEmptyParts);
        QCOMPARE(lines.size(), 1 + 1 + 37);
        QVERIFY(lines[0].contains("eq. (31)"));
        QVERIFY(lines[1].contains("e_p T [N]"));
        QVERIFY(lines[2].startsWith("healthy,"));
    }

    void orderThreeAddsTriples() {
        view_->orderBox()->setCurrentIndex(2);
        QCOMPARE(doc_.maxFaultOrder(), 3);
        QVERIFY(waitForAnalysis(doc_));
        QCOMPARE(view_->model()->rowCount(), 1 + 8 + 28 + 56);
        QVERIFY(view_->summaryLabel()->text().contains("Order 3: 56 case(s)"));
        view_->orderBox()->setCurrentIndex(1);
        QVERIFY(waitForAnalysis(doc_));
    }

    void hexacopterSingleFaultsAreMarginal() {
        // Hexa PNPNPN (last: it replaces the project): M1..M6 and M14, M25, M36 are marginal, in their own
        // colour, filter and count, with the weak direction in the tooltip and drawn in the hover section.
        doc_.openFile(projectPath("hexa-pnpnpn.json"));
        QVERIFY(waitForAnalysis(doc_));
        FaultTableModel* m = view_->model();
        QCOMPARE(m->rowCount(), 1 + 6 + 15);
        for (int r = 1; r <= 6; ++r) {
            const QModelIndex i = m->index(r, FaultTableModel::Class);
            QCOMPARE(i.data().toString(), QStringLiteral("marginal"));
            QCOMPARE(i.data(Qt::BackgroundRole).value<QBrush>().color(), style::classBackground(HoverClass::Marginal));
            const QString tip = i.data(Qt::ToolTipRole).toString();
            QVERIFY2(tip.contains("The paper's classification (residual only): controllable"), qPrintable(tip));
            QVERIFY2(tip.contains("weak direction"), qPrintable(tip));
        }
        QVERIFY(
            m->index(1, 0)
                .data(Qt::ToolTipRole)
                .toString()
                .contains(
                    "n = [0.000, 0.150, 0.000, -0.989] (N, N m): cannot add a combination of yaw torque clockwise"));
        QVERIFY(style::classColour(HoverClass::Marginal) != style::classColour(HoverClass::Controllable));
        view_->classFilter()->setCurrentIndex(static_cast<int>(HoverClass::Marginal) + 1);
        QCOMPARE(view_->proxy()->rowCount(), 6 + 3);
        view_->classFilter()->setCurrentIndex(0);
        const QString summary = view_->summaryLabel()->text();
        QVERIFY2(summary.contains("Order 1: 6 case(s) · 0 controllable (0.0 %) · 6 marginal (100.0 %)"),
                 qPrintable(summary));

        HoverSectionView section(&doc_);
        section.resize(420, 420);
        doc_.setCurrentFault(parseFaultSpec("1", 6));
        QVERIFY(waitForAnalysis(doc_));
        QVERIFY(doc_.sections() && doc_.sections()->fault.name() == "M1");
        QCOMPARE(doc_.sections()->hover.hoverClass, HoverClass::Marginal);
        // The arrow along +tau_x (n's tau_x, tau_y part is (0.15, 0)) in the marginal colour, from hover (the
        // plot's centre) to the right; none to the left. The band left out the text at the foot of the plot.
        const QImage image = section.grab().toImage();
        const QColor arrow = style::classColour(HoverClass::Marginal).darker(130);
        int right = 0, left = 0;
        const int cx = image.width() / 2;
        for (int y = image.height() * 35 / 100; y < image.height() * 62 / 100; ++y)
            for (int x = cx - 60; x < cx + 60; ++x) {
                const QColor c = image.pixelColor(x, y);
                if (std::abs(c.red() - arrow.red()) + std::abs(c.green() - arrow.green()) +
                        std::abs(c.blue() - arrow.blue()) <
                    12)
                    (x > cx ? right : left)++;
            }
        QVERIFY2(right > 40 && left == 0,
                 qPrintable(QString("%1 arrow pixels right of centre, %2 left").arg(right).arg(left)));
        QVERIFY(image.save(QDir::temp().filePath("mavrisk-hover-section-marginal.png")));
    }

    void wrenchNoteOnTiltedFrames() {
        // A planar frame under 4d has no note; a quadcopter whose axes lean 10 deg forward says how large
        // the neglected lateral force is (m g tan 10 deg = 17.6 % of m g); under 6d the note names the space.
        QVERIFY(view_->model()->wrenchNote().isEmpty());
        studio::Document doc;
        doc.openFile(sourceTreeFile("/tests/core/data/wrench6d/quad-tilt10.json"));
        FaultMatrixView view(&doc);
        QVERIFY(waitForAnalysis(doc));
        const QString note = view.model()->wrenchNote();
        QVERIFY2(note.contains("neglects") && note.contains("17.6 % of m g"), qPrintable(note));
        QVERIFY2(view.summaryLabel()->text().contains(note), qPrintable(view.summaryLabel()->text()));
        const QString tip =
            view.model()->data(view.model()->index(0, FaultTableModel::Class), Qt::ToolTipRole).toString();
        QVERIFY2(tip.contains("Neglected lateral force"), qPrintable(tip));
        QVERIFY(doc.setWrenchModel(WrenchModel::Full6D).accepted());
        QVERIFY(waitForAnalysis(doc));
        QVERIFY2(view.model()->wrenchNote().contains("dimension 5"), qPrintable(view.model()->wrenchNote()));
    }

    // Once, a failed rotor's base row ("base (M5 failed)") widened the first column so that Facets was
    // cut and a horizontal scrollbar appeared at 1280 x 800. At the dock's widths in the window
    // (1280 x 800: 885 px, 1600 x 1000: 1105 px) every column shows whole, with one or two rotors
    // weakened; the base row's full name is in its tooltip.
    void allColumnsShownWithAFailedRotor_data() {
        QTest::addColumn<int>("width");
        QTest::addColumn<bool>("twoRotors");
        for (int width : {885, 1105})
            for (bool two : {false, true}) QTest::addRow("%d px, %s", width, two ? "two rotors" : "M5") << width << two;
    }
    void allColumnsShownWithAFailedRotor() {
        QFETCH(int, width);
        QFETCH(bool, twoRotors);
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        FaultMatrixView view(&doc);
        view.resize(width, 300);
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        QVERIFY(doc.setRotorCapacity(4, 0.0).accepted());
        if (twoRotors) QVERIFY(doc.setRotorCapacity(1, 0.5).accepted());
        QVERIFY(waitForAnalysis(doc));
        QTableView* t = view.table();
        const QString base = t->model()->index(0, FaultTableModel::FaultName).data().toString();
        QVERIFY2(base.startsWith("base (M"), qPrintable(base));
        QVERIFY(t->model()->index(0, FaultTableModel::FaultName).data(Qt::ToolTipRole).toString().contains(base));
        QTest::qWait(50);  // the columns' widths follow the new rows
        QVERIFY(savePicture(view.grab(),
                            QStringLiteral("fault-matrix-failed-%1%2.png").arg(width).arg(twoRotors ? "-two" : "")));
        const QHeaderView* h = t->horizontalHeader();
        for (int c = 0; c < h->count(); ++c) {
            const int right = h->sectionViewportPosition(c) + h->sectionSize(c);
            QVERIFY2(h->sectionViewportPosition(c) >= 0 && right <= t->viewport()->width() + 1,
                     qPrintable(QStringLiteral("column %1 ends at %2, the viewport is %3 wide")
                                    .arg(t->model()->headerData(c, Qt::Horizontal).toString())
                                    .arg(right)
                                    .arg(t->viewport()->width())));
        }
        QVERIFY(!t->horizontalScrollBar()->isVisible());
        // The name column still shows the fault names whole.
        QVERIFY(t->columnWidth(FaultTableModel::FaultName) >= t->fontMetrics().horizontalAdvance("M123") + 8);
    }
};

QTEST_MAIN(TestFaultMatrix)
#include "test_fault_matrix.moc"
