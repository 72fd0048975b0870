#pragma once
// Internal to io. VTK reports failures by printing them (vtkErrorMacro) unless the object that
// fails has an observer for its error and warning events; this observer collects the messages
// instead, so that library code prints nothing and the message can travel in an OutputError.
// Only VTK's own base class is named here (forward declared): the header stays light.
#include <memory>
#include <string>

class vtkObject;

namespace runout::io::detail {

class VtkErrorCapture {
 public:
  explicit VtkErrorCapture(vtkObject& watched);
  ~VtkErrorCapture();
  VtkErrorCapture(const VtkErrorCapture&) = delete;
  VtkErrorCapture& operator=(const VtkErrorCapture&) = delete;

  bool has_error() const;
  // Every error and warning message received, joined; empty when there was none.
  std::string messages() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace runout::io::detail
