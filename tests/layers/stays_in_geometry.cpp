// Must compile with the geometry layer's include path: its own headers and the text layer's
// (the control of climbs_text_to_geometry).
#include "holdfast/geometry/lip.h"
#include "text/enum_names.h"
#include "text/number_text.h"
