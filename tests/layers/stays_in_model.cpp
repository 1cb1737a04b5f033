// Must compile with the model layer's include path: the model sees itself and geometry (the
// control that the harness compiles at all).
#include "holdfast/geometry/placement_region.h"
#include "holdfast/model/cup.h"
int main() { return holdfast::Cup(holdfast::Lip::Circle(0.01, {0, 0})).rim == 0.0 ? 0 : 1; }
