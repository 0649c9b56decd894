#pragma once
/// @file vtk_errors.h
/// Internal to io: VTK's error and warning events caught, so that its complaints become
/// exceptions rather than console output.

#include <vtkAlgorithm.h>
#include <vtkCommand.h>
#include <vtkExecutive.h>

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

}  // namespace treemesh::io::detail
