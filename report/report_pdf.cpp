#include "report/report_pdf.h"

#include <QAbstractTextDocumentLayout>
#include <QBuffer>
#include <QPageSize>
#include <QPainter>
#include <QPdfWriter>
#include <QTextBlock>
#include <QTextCursor>
#include <QTextDocument>
#include <QTextTable>
#include <QUrl>
#include <cmath>
#include <exception>
#include <memory>
#include <vector>

#include "core/base/output_files.h"
#include "report/report_html.h"

namespace mavrisk::report {

using namespace pdf_page;

namespace {

// QTextDocument's CSS subset (the PDF).
const char* kPdfCss =
    "h1{font-size:20pt;} h2{font-size:14pt; margin-top:6px; margin-bottom:6px;} h3{font-size:11pt;}"
    "p{margin-top:3px; margin-bottom:3px;} table.data{border-collapse:collapse; font-size:7pt; margin-bottom:6px;}"
    "th{background-color:#e8e8e8; font-weight:bold;} p.caption{margin-top:8px; margin-bottom:3px;}"
    "p.figure{margin-top:8px; margin-bottom:2px;} p.figcaption{margin-bottom:10px;} p.part{font-size:7pt;}"
    "p.note{color:#444444;} code{font-family:'DejaVu Sans Mono';}";

// The first block at or after `from` that ends a page while what belongs to it starts the next: a
// heading and the text after it, a table's caption and its first rows, a figure and its caption
// (QTextDocument knows no keep-with-next). -1: none.
int firstSplit(const QTextDocument& doc, double pageHeight, int from) {
    QAbstractTextDocumentLayout* layout = doc.documentLayout();
    auto pageOf = [&](double y) { return static_cast<int>(std::floor(y / pageHeight)); };
    auto top = [&](const QTextBlock& b) { return pageOf(layout->blockBoundingRect(b).top() + 1); };
    auto bottom = [&](const QTextBlock& b) { return pageOf(layout->blockBoundingRect(b).bottom() - 1); };
    for (QTextBlock b = doc.findBlockByNumber(from); b.isValid(); b = b.next()) {
        if (QTextCursor(b).currentTable()) continue;
        const QString text = b.text();
        const QTextBlock next = b.next();
        if (!next.isValid()) break;
        bool split = false;
        if (b.blockFormat().headingLevel() > 0) {
            split = bottom(b) != top(next);
        } else if (text.startsWith(QStringLiteral("Table "))) {
            QTextBlock c = next;  // the first data row of the table that follows
            while (c.isValid() && !QTextCursor(c).currentTable()) c = c.next();
            if (!c.isValid()) continue;
            QTextTable* table = QTextCursor(c).currentTable();
            const QTextBlock firstRow = table->rows() > 1 ? table->cellAt(1, 0).firstCursorPosition().block() : c;
            split = top(b) != bottom(firstRow);
        } else if (text == QString(QChar::ObjectReplacementCharacter) &&
                   next.text().startsWith(QStringLiteral("Figure "))) {
            split = top(b) != bottom(next);
        }
        if (split) return b.blockNumber();
    }
    return -1;
}

void breakBefore(QTextDocument& doc, int blockNumber) {
    const QTextBlock b = doc.findBlockByNumber(blockNumber);
    QTextBlockFormat f = b.blockFormat();
    f.setPageBreakPolicy(f.pageBreakPolicy() | QTextFormat::PageBreak_AlwaysBefore);
    QTextCursor(b).setBlockFormat(f);
}

}  // namespace

QString writeReportPdf(const ReportContent& content, const QString& path) {
    // Painted into memory, then written as every output is (atomically, or through a stream).
    QByteArray pdf;
    QBuffer file(&pdf);
    file.open(QIODevice::WriteOnly);

    // Lay out at 96 dpi whatever the screen: figure widths and font sizes are then fixed on paper.
    QImage layoutDevice(8, 8, QImage::Format_ARGB32);
    layoutDevice.setDotsPerMeterX(qRound(kDpi / 0.0254));
    layoutDevice.setDotsPerMeterY(qRound(kDpi / 0.0254));
    const QString html = reportHtml(content, false);
    const QSizeF page(textWidthPx(), textHeightPx());
    std::vector<int> breaks;
    auto makeDocument = [&] {
        auto doc = std::make_unique<QTextDocument>();
        doc->documentLayout()->setPaintDevice(&layoutDevice);
        doc->setUseDesignMetrics(true);
        QFont font(QStringLiteral("DejaVu Sans"));
        font.setPointSizeF(9);
        doc->setDefaultFont(font);
        doc->setDocumentMargin(0);
        doc->setDefaultStyleSheet(QString::fromLatin1(kPdfCss));
        for (const ReportFigure& f : content.figures)
            doc->addResource(QTextDocument::ImageResource, QUrl(QStringLiteral("fig%1.png").arg(f.number)), f.image);
        doc->setHtml(html);
        for (int b : breaks) breakBefore(*doc, b);  // before the first layout: edits after it leave stale lines
        doc->setPageSize(page);
        return doc;
    };
    auto docPtr = makeDocument();
    // Each added break moves everything after it, so lay out afresh and look again after it.
    for (int round = 0; round < 200; ++round) {
        const int split = firstSplit(*docPtr, page.height(), breaks.empty() ? 0 : breaks.back() + 1);
        if (split < 0) break;
        breaks.push_back(split);
        docPtr = makeDocument();
    }
    QTextDocument& doc = *docPtr;
    const int pages = doc.pageCount();

    QPdfWriter writer(&file);
    writer.setPageSize(QPageSize(QPageSize::A4));
    writer.setPageMargins(QMarginsF(0, 0, 0, 0));
    writer.setResolution(300);
    writer.setTitle(content.title);
    writer.setCreator(QStringLiteral("MAV Risk Studio %1").arg(content.version));
    QPainter painter;
    if (!painter.begin(&writer)) return QStringLiteral("%1: cannot start the PDF").arg(path);
    const double scale = writer.resolution() / kDpi;
    QFont small(QStringLiteral("DejaVu Sans"));
    small.setPixelSize(11);
    for (int i = 0; i < pages; ++i) {
        if (i > 0) writer.newPage();
        painter.save();
        painter.scale(scale, scale);
        // Running head (not on the title page) and page number.
        painter.setFont(small);
        painter.setPen(QColor(90, 90, 90));
        const double left = mmToPx(kMarginSideMm), right = mmToPx(kPageWidthMm - kMarginSideMm);
        if (i > 0) {
            const double y = mmToPx(kMarginTopMm) - 12;
            painter.drawText(QRectF(left, y - 16, right - left, 16), Qt::AlignLeft | Qt::AlignBottom, content.title);
            painter.drawText(QRectF(left, y - 16, right - left, 16), Qt::AlignRight | Qt::AlignBottom, content.date);
            painter.drawLine(QPointF(left, y), QPointF(right, y));
        }
        const double fy = mmToPx(kPageHeightMm - kMarginBottomMm) + 10;
        painter.drawText(QRectF(left, fy, right - left, 16), Qt::AlignHCenter | Qt::AlignTop,
                         QStringLiteral("Page %1 of %2").arg(i + 1).arg(pages));
        painter.translate(left, mmToPx(kMarginTopMm) - i * page.height());
        QAbstractTextDocumentLayout::PaintContext ctx;
        ctx.clip = QRectF(0, i * page.height(), page.width(), page.height());
        ctx.palette.setColor(QPalette::Text, Qt::black);
        painter.setClipRect(ctx.clip);
        doc.documentLayout()->draw(&painter, ctx);
        painter.restore();
    }
    painter.end();
    file.close();
    try {
        writeFileAtomically(path.toStdString(), pdf.toStdString());
    } catch (const std::exception& e) {
        return QString::fromStdString(e.what());
    }
    return {};
}

}  // namespace mavrisk::report
