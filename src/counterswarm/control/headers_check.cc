// Compiles every public control header on its own (include hygiene).
#include "counterswarm/control/cascade.h"
