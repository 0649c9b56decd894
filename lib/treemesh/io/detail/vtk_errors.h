#pragma once
/// @file vtk_errors.h
/// Internal to io: VTK's error and warning events caught, so that its complaints become
/// exceptions rather than console output.

#include <vtkAlgorithm.h>
#include <vtkCommand.h>
#include <vtkExecutive.h>
#include <vtkLogger.h>
#include <vtkOutputWindow.h>
#include <vtkSmartPointer.h>

#include <string>

namespace treemesh::io::detail {

/// Collects the first error (and warning) VTK reports instead of letting it print.
class VtkErrors : public vtkCommand {
 public:
  static VtkErrors* New() { return new VtkErrors; }
  void Execute(vtkObject*, unsigned long event, void* data) override {
    const char* text = static_cast<const char*>(data);
    std::string msg = text ? text : "unknown VTK error";
    while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' ')) msg.pop_back();
    // VTK's texts start with "ERROR: In FILE, line N\nvtkClass (0x...): what"; keep the what.
    if (auto p = msg.rfind("): "); p != std::string::npos) msg = msg.substr(p + 3);
    if (event == vtkCommand::ErrorEvent && error.empty()) error = msg;
    if (event == vtkCommand::WarningEvent && warning.empty()) warning = msg;
  }
  /// Collects the errors and warnings of `a` and of its executive.
  void watch(vtkAlgorithm* a) {
    for (vtkObject* o : {static_cast<vtkObject*>(a), static_cast<vtkObject*>(a->GetExecutive())}) {
      o->AddObserver(vtkCommand::ErrorEvent, this);
      o->AddObserver(vtkCommand::WarningEvent, this);
    }
  }
  std::string error, warning;
};

/// While alive, VTK prints nothing: neither its logger (which writes the errors of objects without
/// an error observer, such as the cells and arrays a reader makes inside, to stderr) nor its
/// output window. The library never prints; the reader's own errors still reach its `VtkErrors`.
/// Not thread-safe: both are process-wide. The logger's level comes back as its cutoff (VTK has
/// no getter for the stderr level alone; they are equal unless a log file or callback is set).
class QuietVtkOutput {
 public:
  QuietVtkOutput()
      : previous_(vtkOutputWindow::GetInstance()), level_(vtkLogger::GetCurrentVerbosityCutoff()) {
    vtkOutputWindow::SetInstance(vtkSmartPointer<Silent>::Take(Silent::New()));
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  }
  ~QuietVtkOutput() {
    vtkLogger::SetStderrVerbosity(level_);
    vtkOutputWindow::SetInstance(previous_);
  }
  QuietVtkOutput(const QuietVtkOutput&) = delete;
  QuietVtkOutput& operator=(const QuietVtkOutput&) = delete;

 private:
  class Silent : public vtkOutputWindow {
   public:
    static Silent* New() {
      auto* s = new Silent;
      s->InitializeObjectBase();
      return s;
    }
    void DisplayText(const char*) override {}
  };
  vtkSmartPointer<vtkOutputWindow> previous_;
  vtkLogger::Verbosity level_;
};

}  // namespace treemesh::io::detail
