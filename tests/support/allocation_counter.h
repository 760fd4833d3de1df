// AllocationCount(): how many times the replaced global operator new (plain form) has run in
// this test binary, for tests that check a hot path allocates nothing. The replacement lives
// in allocation_counter.cc; link cs_test_allocation_counter to get it (the aligned forms
// keep their default implementation).
#pragma once

#include <cstdint>

namespace counterswarm::testing {

int64_t AllocationCount();

}  // namespace counterswarm::testing
