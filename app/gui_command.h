#pragma once

#include "app/source_spec.h"
#include "ui/main_window.h"

namespace heed::app {

// The window's opener for every SOURCE `heed recognize` takes, through
// app/source_spec.cc (scenario, `heed simulate` folder with the scenario
// found beside it, video:L,R / camera:L,R with --calibration and --layout
// given as part of `args`).
ui::SpecOpener SourceSpecOpener(const SourceArguments& extra);

// True when a window can be shown: $DISPLAY or $WAYLAND_DISPLAY is set, or
// QT_QPA_PLATFORM names a platform that needs neither.
bool HaveDisplay();

}  // namespace heed::app
