#pragma once
// The viewer's window: GLFW, Dear ImGui and the model drawn by lapdeform::render.

#include <lapdeform/view/model.h>
#include <lapdeform/view/script.h>

#include <functional>
#include <string>

namespace lapdeform::view {

/// Opens a window on `model` and runs until it is closed or, with a script, until the script
/// quits or ends. The controls and the script act on the model alike.
/// \param script the commands to run one a frame (for tests and measurements), or nullptr
/// \param note   told each line the user should read (a screenshot written), without a newline
/// \throw Error when no window can be opened; InvalidInput naming the script's line as
///        `run_line` does; IoError when a screenshot cannot be written.
void run_window(Model& model, const Script* script, const std::function<void(const std::string&)>& note);

}  // namespace lapdeform::view
