#pragma once
// Multi-field dialogs; each accepted dialog is one undoable command. Values the engine refuses
// (negative mass, zero b, ...) keep the dialog open with the engine's message.
#include <QDialog>

#include "core/analysis/airframe.h"
#include "core/project/project.h"

class QLineEdit;
class QDoubleSpinBox;
class QSpinBox;
class QLabel;

namespace mavrisk::studio {
class Document;
}  // namespace mavrisk::studio

namespace mavrisk::widgets {

// Project name, mass, gravity, inertia, rotor inertia and the aerodynamic coefficients.
class AirframePropertiesDialog : public QDialog {
    Q_OBJECT
public:
    AirframePropertiesDialog(studio::Document* document, QWidget* parent = nullptr);
    // The edited project (valid only after accept()).
    Project editedProject() const;
    // Fills the fields from text (tests use it; the UI fills them by typing).
    QLineEdit* field(const QString& name) const;
    void accept() override;

private:
    studio::Document* document_;
    QLabel* error_;
    std::vector<std::pair<QString, QLineEdit*>> fields_;
};

// The paper's symmetric frame: 2n rotors, arm length l, spin string, coefficients.
class SymmetricFrameDialog : public QDialog {
    Q_OBJECT
public:
    SymmetricFrameDialog(const Airframe& current, QWidget* parent = nullptr);
    SymmetricFrameSpec spec() const;
    QLineEdit* field(const QString& name) const;
    void accept() override;

private:
    QLabel* error_;
    std::vector<std::pair<QString, QLineEdit*>> fields_;
    SymmetricFrameSpec base_;
};

}  // namespace mavrisk::widgets
