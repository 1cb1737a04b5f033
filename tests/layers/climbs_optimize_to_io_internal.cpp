// Must NOT compile with the optimize layer's include path: io's internal headers are above it.
#include "io/atomic_file.h"
