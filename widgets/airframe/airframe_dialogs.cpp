#include "widgets/airframe/airframe_dialogs.h"

#include <QDialogButtonBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QLabel>
#include <QLineEdit>
#include <QLocale>
#include <QVBoxLayout>

#include "core/base/errors.h"
#include "studio/document.h"

namespace mavrisk::widgets {

namespace {

QLineEdit* addField(QFormLayout* form, std::vector<std::pair<QString, QLineEdit*>>& fields, const QString& key,
                    const QString& label, const QString& value, const QString& tip) {
    auto* edit = new QLineEdit(value);
    edit->setObjectName(key);
    edit->setToolTip(tip);
    form->addRow(label, edit);
    fields.emplace_back(key, edit);
    return edit;
}

// The footer both dialogs share: a red line for the engine's refusal, then OK / Cancel.
QLabel* addErrorLineAndButtons(QDialog* dialog, QBoxLayout* layout) {
    auto* error = new QLabel;
    error->setStyleSheet(QStringLiteral("color: #b00000"));
    error->setWordWrap(true);
    layout->addWidget(error);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
    QObject::connect(buttons, &QDialogButtonBox::accepted, dialog, &QDialog::accept);
    QObject::connect(buttons, &QDialogButtonBox::rejected, dialog, &QDialog::reject);
    layout->addWidget(buttons);
    return error;
}

QLineEdit* findField(const std::vector<std::pair<QString, QLineEdit*>>& fields, const QString& name) {
    for (const auto& [key, edit] : fields)
        if (key == name) return edit;
    return nullptr;
}

// Parses a number field; throws ValidationError naming it when the text is not a number.
double number(const std::vector<std::pair<QString, QLineEdit*>>& fields, const QString& name, const QString& label) {
    bool ok = false;
    const QString text = findField(fields, name)->text().trimmed();
    const double v = QLocale::c().toDouble(text, &ok);
    if (!ok) throw ValidationError(label.toStdString(), "'" + text.toStdString() + "' is not a number");
    return v;
}

QString num(double v) { return QString::number(v, 'g', 10); }

}  // namespace

AirframePropertiesDialog::AirframePropertiesDialog(studio::Document* document, QWidget* parent)
    : QDialog(parent), document_(document) {
    setWindowTitle(tr("Airframe properties"));
    auto* layout = new QVBoxLayout(this);
    auto* form = new QFormLayout;
    const Project& p = document->project();
    const Airframe& a = p.airframe;
    QLineEdit* names[2] = {
        addField(form, fields_, "name", tr("Project name"), QString::fromStdString(p.name),
                 tr("Shown in the window title")),
        addField(form, fields_, "airframe", tr("Airframe name"), QString::fromStdString(a.name), tr("Airframe label"))};
    // Wide enough for the whole name (a QLineEdit's default width cut "octo-ppnnppnn (paper ...").
    for (QLineEdit* edit : names)
        edit->setMinimumWidth(std::min(640, edit->fontMetrics().horizontalAdvance(edit->text()) + 24));
    addField(form, fields_, "mass", tr("Mass m [kg]"), num(a.mass_kg), tr("Vehicle mass [kg], positive"));
    addField(form, fields_, "gravity", tr("Gravity g [m/s²]"), num(a.gravity_mps2),
             tr("Gravitational acceleration [m/s²]"));
    addField(form, fields_, "ixx", tr("I_xx [kg m²]"), num(a.inertia_kgm2.x()),
             tr("Moment of inertia about x [kg m²]"));
    addField(form, fields_, "iyy", tr("I_yy [kg m²]"), num(a.inertia_kgm2.y()),
             tr("Moment of inertia about y [kg m²]"));
    addField(form, fields_, "izz", tr("I_zz [kg m²]"), num(a.inertia_kgm2.z()),
             tr("Moment of inertia about z [kg m²]"));
    addField(form, fields_, "izzm", tr("Rotor inertia I_zzm [kg m²]"), num(a.rotorInertia_kgm2),
             tr("Inertia of one rotor about its axis [kg m²] (0: no gyroscopic term)"));
    layout->addLayout(form);

    // The air: used by the simulation (and the exact-wrench planner) when aerodynamics is on; all 0: none.
    auto* air = new QGroupBox(tr("Aerodynamics (used when the simulation's aerodynamics is on; 0: none)"));
    auto* airForm = new QFormLayout(air);
    const AerodynamicCoefficients& c = a.aerodynamics;
    const char* axes[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k) {
        addField(airForm, fields_, QStringLiteral("cd%1").arg(axes[k]), tr("Body drag C_d,%1 [-]").arg(axes[k]),
                 num(c.bodyDragCoefficient[k]),
                 tr("Drag coefficient along the body %1 axis, 0-10: F = -½ ρ C_d A |v| v per axis").arg(axes[k]));
        addField(airForm, fields_, QStringLiteral("area%1").arg(axes[k]), tr("Reference area A_%1 [m²]").arg(axes[k]),
                 num(c.referenceArea_m2[k]), tr("Area facing the air along the body %1 axis [m²]").arg(axes[k]));
    }
    addField(airForm, fields_, "kdrag", tr("Rotor drag k_drag [N s²/(rad m)]"), num(c.rotorDragCoefficient),
             tr("Per rotor: F = -Ω k_drag v⊥, v⊥ the hub's airspeed in the rotor plane (RotorS / PX4 Gazebo "
                "motor model)"));
    addField(airForm, fields_, "kroll", tr("Rolling moment k_roll [N s²/rad]"), num(c.rollingMomentCoefficient),
             tr("Per rotor: M = -Ω k_roll v⊥ (RotorS / PX4 Gazebo motor model)"));
    addField(airForm, fields_, "radius", tr("Rotor radius R [m]"), num(c.rotorRadius_m),
             tr("Propeller radius of the ground effect (Cheeseman-Bennett; 0: no ground effect)"));
    layout->addWidget(air);
    error_ = addErrorLineAndButtons(this, layout);
}

QLineEdit* AirframePropertiesDialog::field(const QString& name) const { return findField(fields_, name); }

Project AirframePropertiesDialog::editedProject() const {
    Project p = document_->project();
    p.name = field("name")->text().toStdString();
    p.airframe.name = field("airframe")->text().toStdString();
    p.airframe.mass_kg = number(fields_, "mass", "mass");
    p.airframe.gravity_mps2 = number(fields_, "gravity", "gravity");
    p.airframe.inertia_kgm2 = {number(fields_, "ixx", "inertia[0]"), number(fields_, "iyy", "inertia[1]"),
                               number(fields_, "izz", "inertia[2]")};
    p.airframe.rotorInertia_kgm2 = number(fields_, "izzm", "rotor_inertia");
    AerodynamicCoefficients& c = p.airframe.aerodynamics;
    const char* axes[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k) {
        const std::string index = "[" + std::to_string(k) + "]";
        c.bodyDragCoefficient[k] = number(fields_, QStringLiteral("cd%1").arg(axes[k]),
                                          QString::fromStdString("aerodynamics.body_drag_coefficient" + index));
        c.referenceArea_m2[k] = number(fields_, QStringLiteral("area%1").arg(axes[k]),
                                       QString::fromStdString("aerodynamics.reference_area" + index));
    }
    c.rotorDragCoefficient = number(fields_, "kdrag", "aerodynamics.rotor_drag_coefficient");
    c.rollingMomentCoefficient = number(fields_, "kroll", "aerodynamics.rolling_moment_coefficient");
    c.rotorRadius_m = number(fields_, "radius", "aerodynamics.rotor_radius");
    return p;
}

void AirframePropertiesDialog::accept() {
    try {
        const Project p = editedProject();
        validateAirframe(p.airframe);
        const QString error = document_->editProject(p, tr("Edit airframe properties")).message();
        if (!error.isEmpty()) throw ValidationError("", error.toStdString());
        QDialog::accept();
    } catch (const Error& e) {
        error_->setText(tr("Refused: %1").arg(QString::fromStdString(e.what())));
    }
}

SymmetricFrameDialog::SymmetricFrameDialog(const Airframe& current, QWidget* parent) : QDialog(parent) {
    setWindowTitle(tr("Symmetric frame (paper Sec. 2.3)"));
    // Start from the current airframe's body and first rotor where there is one.
    base_.name = current.name;
    base_.mass_kg = current.mass_kg;
    base_.gravity_mps2 = current.gravity_mps2;
    base_.inertia_kgm2 = current.inertia_kgm2;
    base_.rotorInertia_kgm2 = current.rotorInertia_kgm2;
    if (!current.rotors.empty()) {
        const Rotor& r = current.rotors.front();
        base_.thrustCoefficient = r.thrustCoefficient;
        base_.dragCoefficient = r.dragCoefficient;
        base_.omegaMax_radps = r.omegaMax_radps;
        base_.armLength_m = r.position_m.head<2>().norm();
        base_.rotorCount = current.rotorCount();
        QString spins;
        for (const Rotor& rr : current.rotors) spins += rr.spin == Spin::CW ? 'N' : 'P';
        base_.spins = spins.toStdString();
    }
    auto* layout = new QVBoxLayout(this);
    auto* note =
        new QLabel(tr("Rotor k (k = 0 … 2n−1) sits at angle 360k/(2n)° from +y towards +x on an arm of "
                      "length l. Spins: P = counter-clockwise, N = clockwise (seen from above)."));
    note->setWordWrap(true);
    layout->addWidget(note);
    auto* form = new QFormLayout;
    addField(form, fields_, "count", tr("Rotors 2n"), QString::number(base_.rotorCount),
             tr("Even number of rotors, 4 … 24"));
    addField(form, fields_, "arm", tr("Arm length l [m]"), num(base_.armLength_m),
             tr("Distance of each rotor from the centre [m]"));
    addField(form, fields_, "spins", tr("Spin string"), QString::fromStdString(base_.spins),
             tr("One letter per rotor: P (CCW) or N (CW), e.g. PPNNPPNN"));
    addField(form, fields_, "b", tr("b [N s²/rad²]"), num(base_.thrustCoefficient),
             tr("Thrust coefficient [N s²/rad²]"));
    addField(form, fields_, "d", tr("d [N m s²/rad²]"), num(base_.dragCoefficient),
             tr("Drag coefficient [N m s²/rad²]"));
    addField(form, fields_, "omega", tr("ω_max [rad/s]"), num(base_.omegaMax_radps), tr("Maximum rotor speed [rad/s]"));
    addField(form, fields_, "mass", tr("Mass m [kg]"), num(base_.mass_kg), tr("Vehicle mass [kg]"));
    layout->addLayout(form);
    error_ = addErrorLineAndButtons(this, layout);
}

QLineEdit* SymmetricFrameDialog::field(const QString& name) const { return findField(fields_, name); }

SymmetricFrameSpec SymmetricFrameDialog::spec() const {
    SymmetricFrameSpec s = base_;
    bool ok = false;
    s.rotorCount = field("count")->text().trimmed().toInt(&ok);
    if (!ok)
        throw ValidationError("rotor_count", "'" + field("count")->text().toStdString() + "' is not a whole number");
    s.armLength_m = number(fields_, "arm", "arm_length");
    s.spins = field("spins")->text().trimmed().toUpper().toStdString();
    s.thrustCoefficient = number(fields_, "b", "thrust_coefficient");
    s.dragCoefficient = number(fields_, "d", "drag_coefficient");
    s.omegaMax_radps = number(fields_, "omega", "omega_max");
    s.mass_kg = number(fields_, "mass", "mass");
    if (s.spins.size() != static_cast<std::size_t>(s.rotorCount))
        throw ValidationError("spins", "needs one letter per rotor (" + std::to_string(s.rotorCount) + "), got " +
                                           std::to_string(s.spins.size()));
    s.name = std::to_string(s.rotorCount) + "-rotor " + s.spins;
    return s;
}

void SymmetricFrameDialog::accept() {
    try {
        validateAirframe(makeSymmetricAirframe(spec()));
        QDialog::accept();
    } catch (const Error& e) {
        error_->setText(tr("Refused: %1").arg(QString::fromStdString(e.what())));
    }
}

}  // namespace mavrisk::widgets
