#include "io/vtk_error_capture.hpp"

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkNew.h>
#include <vtkObject.h>

namespace runout::io::detail {

struct VtkErrorCapture::State {
  vtkObject* watched = nullptr;
  vtkNew<vtkCallbackCommand> callback;
  unsigned long error_tag = 0;
  unsigned long warning_tag = 0;
  bool has_error = false;
  std::string messages;
};

VtkErrorCapture::VtkErrorCapture(vtkObject& watched) : state_(std::make_unique<State>()) {
  state_->watched = &watched;
  state_->callback->SetClientData(state_.get());
  // A captureless lambda inside a member can name the private State and still convert to the
  // plain function pointer vtkCallbackCommand wants.
  state_->callback->SetCallback([](vtkObject*, unsigned long event, void* client_data, void* call_data) {
    auto* state = static_cast<State*>(client_data);
    if (event == vtkCommand::ErrorEvent) {
      state->has_error = true;
    }
    if (call_data != nullptr) {
      if (!state->messages.empty()) {
        state->messages += "; ";
      }
      std::string message = static_cast<const char*>(call_data);
      while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) {
        message.pop_back();
      }
      state->messages += message;
    }
  });
  state_->error_tag = watched.AddObserver(vtkCommand::ErrorEvent, state_->callback);
  state_->warning_tag = watched.AddObserver(vtkCommand::WarningEvent, state_->callback);
}

VtkErrorCapture::~VtkErrorCapture() {
  state_->watched->RemoveObserver(state_->error_tag);
  state_->watched->RemoveObserver(state_->warning_tag);
}

bool VtkErrorCapture::has_error() const { return state_->has_error; }

std::string VtkErrorCapture::messages() const { return state_->messages; }

}  // namespace runout::io::detail
