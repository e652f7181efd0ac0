#pragma once

#include <memory>
#include <string>

#include "engine/core/status.h"
#include "engine/io/frame_source.h"
#include "engine/perception/desk_layout.h"
#include "engine/sim/scenario.h"

namespace heed::app {

// The SOURCE argument of `heed track` and `heed recognize`, with the options
// that say where the desk layout comes from.
struct SourceArguments {
  std::string spec;              // SCENARIO.json, FOLDER, video:LEFT,RIGHT or camera:L,R
  std::string scenario_path;     // --scenario: layout and intrinsics from it
  std::string calibration_spec;  // --calibration LEFT.yaml,RIGHT.yaml
  std::string layout_path;       // --layout desk.json
};

// The field of `args` that a source option (--scenario, --calibration,
// --layout) sets, or nullptr for any other option: every command that takes
// a SOURCE reads these three the same way.
std::string* SourceOptionField(const std::string& option, SourceArguments* args);

// The help text for those, shared by the commands.
extern const char kSourceHelp[];

struct OpenedSource {
  std::unique_ptr<FrameSource> source;
  DeskLayout layout;
  bool has_scenario = false;
  Scenario scenario;  // when the source or --scenario named one
};

// Opens the frame source and loads its desk layout. A failure says what and
// where (a scenario that does not validate, a calibration file that does not
// read, a camera that does not open); `usage_error` tells a malformed
// command line apart from a bad file or device.
Status OpenSource(const SourceArguments& args, OpenedSource* out, bool* usage_error);

}  // namespace heed::app
