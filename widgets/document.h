#pragma once
// The open project: owns the Project, the undo stack, the current fault case and the latest
// analysis. Views read it and change it only through the edit methods below, each of which pushes
// one undoable command (drags merge into one). Analysis re-runs in a background job after each
// change; results arrive by signal on the GUI thread.
#include <QObject>
#include <QString>
#include <QUndoStack>
#include <memory>

#include "core/admissible_set.h"
#include "core/controllability.h"
#include "core/faults.h"
#include "core/project.h"

namespace mavrisk::widgets {

class BackgroundJob;
struct JobOutcome;

// Everything the fault views show for one airframe state.
struct FaultTableResult {
    Airframe airframe;  // the state that was analysed
    int maxOrder = 2;
    FaultTable table;
    double elapsed_ms = 0;
};

struct SectionResult {
    Airframe airframe;
    FaultCase fault;
    AdmissibleSet healthySet, faultSet;
    PolytopeMesh healthyYawFree, faultYawFree;  // tau_z = 0, coordinates (T, tau_x, tau_y)
    PolytopeMesh healthyHover, faultHover;      // T = m g, tau_z = 0, coordinates (tau_x, tau_y)
    double hoverThrust_N = 0;
};

class Document : public QObject {
    Q_OBJECT
public:
    explicit Document(QObject* parent = nullptr);
    ~Document() override;

    const Project& project() const { return project_; }
    const Airframe& airframe() const { return project_.airframe; }
    QUndoStack* undoStack() { return &undoStack_; }
    QString filePath() const { return filePath_; }
    QString displayName() const;  // project name, or the file name
    bool isModified() const { return !undoStack_.isClean(); }

    // Replacing the project clears the undo history. Throws the loader's FileError/ValidationError
    // and leaves the document untouched when the file is bad.
    void openFile(const QString& path);
    void saveAs(const QString& path);  // atomic (core saveProject); marks the stack clean
    void newProject(const Project& project);

    // --- Edits: each one undoable command; an invalid result is refused (returns the message) ---
    // Returns an empty string on success, else the validation message; nothing is changed then.
    QString editAirframe(const Airframe& after, const QString& text);
    QString editProject(const Project& after, const QString& text);
    // `dragId` > 0 merges all moves of one drag gesture into one command.
    QString moveRotor(int rotor, const Eigen::Vector3d& position_m, int dragId = 0);
    QString flipSpin(int rotor);
    QString setRotorCapacity(int rotor, double capacity);
    QString editRotor(int rotor, const Rotor& after, const QString& text);
    QString addRotor(const Rotor& rotor);
    QString removeRotor(int rotor);
    QString applySymmetricFrame(const SymmetricFrameSpec& spec);
    int newDragId() { return ++lastDragId_; }

    // Called by commands only: installs a state without touching the undo stack.
    void applyProjectState(const Project& state);

    // --- Analysis view state (not undoable: it is how one looks, not what the project is) ---
    int maxFaultOrder() const { return maxFaultOrder_; }
    void setMaxFaultOrder(int order);
    const FaultCase& currentFault() const { return currentFault_; }
    void setCurrentFault(const FaultCase& fault);
    // Rotors (0-based) failed or weakened in the current fault case.
    bool isRotorFailedInCurrentFault(int rotor) const;

    const std::shared_ptr<const FaultTableResult>& faultTable() const { return faultTable_; }
    const std::shared_ptr<const SectionResult>& sections() const { return sections_; }
    // True when both results describe the current airframe, order and fault.
    bool analysisIsCurrent() const;
    QString lastAnalysisError() const { return lastAnalysisError_; }

signals:
    void projectChanged();   // any change of name or airframe (edit, undo, redo, open, new)
    void projectReplaced();  // a different project was opened or created
    void filePathChanged();
    void modifiedChanged(bool modified);
    void currentFaultChanged();
    void maxFaultOrderChanged(int order);
    void faultTableUpdated();
    void sectionsUpdated();
    void analysisBusyChanged(bool busy);
    void analysisFailed(const QString& message);
    // An edit was refused; the message names the field (for the status bar / message box).
    void editRejected(const QString& message);

private:
    QString push(const Project& after, const QString& text, int mergeKey = 0);
    void scheduleFaultTable();
    void scheduleSections();
    void replaceProject(const Project& project, const QString& path);
    void onFaultTableJob(const JobOutcome& outcome);
    void onSectionJob(const JobOutcome& outcome);

    Project project_;
    QString filePath_;
    QUndoStack undoStack_;
    int maxFaultOrder_ = 2;
    FaultCase currentFault_;
    int lastDragId_ = 0;
    std::shared_ptr<const FaultTableResult> faultTable_;
    std::shared_ptr<const SectionResult> sections_;
    QString lastAnalysisError_;
    BackgroundJob* tableJob_;
    BackgroundJob* sectionJob_;
};

// Equality of airframes field by field (exact: undo must restore bit for bit).
bool sameAirframe(const Airframe& a, const Airframe& b);
bool sameFault(const FaultCase& a, const FaultCase& b);

}  // namespace mavrisk::widgets
