#pragma once

namespace heed {

// CPU seconds the calling thread has used so far
// (CLOCK_THREAD_CPUTIME_ID). Stage times are measured with it: on a shared
// machine other processes inflate wall-clock times, not this one (issue 11).
double ThreadCpuSeconds();

}  // namespace heed
