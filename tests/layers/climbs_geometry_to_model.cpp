// Must NOT compile with the geometry layer's include path: geometry may not see the model.
#include "holdfast/model/cup.h"
