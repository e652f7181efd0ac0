#pragma once

#include <string>

#include "engine/core/status.h"
#include "engine/session/session.h"

namespace heed {

// A session's per-frame series as CSV that PlotJuggler's CSV loader opens as
// it is: the first column "time" (the frame's capture time, seconds), then
// one column per series, named with '/' so PlotJuggler groups them:
//   trv/<block>, stimulus/<block>, relevant/<block>   (eq. 1)
//   block/<id>/x, block/<id>/y, block/<id>/z          (metres, world frame)
//   confidence/<model>                                (eq. 2), e.g.
//   confidence/placeRightOf(1;4): the model's comma is written ';' so no
//   cell needs quoting. A value a frame does not have is an empty cell.
Status SessionToCsv(const SessionReader& reader, std::string* csv);

}  // namespace heed
