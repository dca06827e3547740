#pragma once
// A band of its own above a VTK scene for the scene's title and legend, so that neither ever covers
// the scene (a legend box inside the scene's viewport sat on the admissible set's top). Before each
// render of the scene's renderer the band is made as high as its contents at the window's current
// width (the legend's entries flow in rows, left to right), and the scene's viewport is the rest of
// the window below it. Text is drawn at fixed pixel sizes, whatever the view's size.
#include <vtkSmartPointer.h>
#include <QColor>
#include <QRect>
#include <QString>
#include <QStringList>
#include <vector>

class vtkActor2D;
class vtkCommand;
class vtkRenderer;
class vtkTextActor;

namespace mavrisk::widgets {

class SceneBand {
public:
    struct Entry {
        QColor colour;  // the entry's square swatch
        QString text;
    };
    // `scene` must already belong to its render window.
    explicit SceneBand(vtkRenderer* scene, int titlePx = 15, int legendPx = 13);
    ~SceneBand();
    SceneBand(const SceneBand&) = delete;
    SceneBand& operator=(const SceneBand&) = delete;

    void setTitle(const QString& title);  // lines separated by '\n'
    QString title() const;                // as drawn
    void setLegend(const std::vector<Entry>& entries);
    void setBackground(double r, double g, double b);

    // Sets the band's and the scene's viewports and places the texts (called before each render).
    void layout();

    // Of the last layout, in display pixels of the render window (origin at the bottom-left).
    QRect band() const { return band_; }
    QRect titleBox() const { return titleBox_; }
    QRect legendBox() const { return legendBox_; }  // empty: no legend
    QRect sceneViewport() const { return sceneViewport_; }
    QStringList legendTexts() const;
    int legendTextPx() const { return legendTextPx_; }  // measured height of the legend's texts

private:
    vtkRenderer* scene_;
    vtkSmartPointer<vtkRenderer> renderer_;  // the band's
    vtkSmartPointer<vtkTextActor> title_;
    std::vector<Entry> entries_;
    std::vector<vtkSmartPointer<vtkTextActor>> texts_;
    vtkSmartPointer<vtkActor2D> swatches_;
    vtkSmartPointer<vtkCommand> command_;
    unsigned long tag_ = 0;
    int titlePx_, legendPx_;
    QRect band_, titleBox_, legendBox_, sceneViewport_;
    int legendTextPx_ = 0;
};

}  // namespace mavrisk::widgets
