// Must NOT compile with the io layer's include path: io may not see the runs.
#include "holdfast/runs/part_run.h"
