// Moved to tests/support/temp_dir.h (cs_test_support); kept so older includes still build.
#pragma once

#include "support/temp_dir.h"
