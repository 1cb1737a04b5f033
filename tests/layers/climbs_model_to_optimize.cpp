// Must NOT compile with the model layer's include path: the model may not see the optimiser.
#include "holdfast/optimize/layout_problem.h"
