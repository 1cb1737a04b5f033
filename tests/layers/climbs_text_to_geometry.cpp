// Must NOT compile with the text layer's include path: geometry is above it.
#include "holdfast/geometry/lip.h"
