// Compiles every public physics header on its own (include hygiene).
#include "counterswarm/physics/airframe.h"
#include "counterswarm/physics/dynamics.h"
#include "counterswarm/physics/quadrotor.h"
#include "counterswarm/physics/scene.h"
