// ErrorOf: the message of the counterswarm::Error a callable throws, for tests that check
// what an error says (not only that there is one).
//
//   EXPECT_NE(ErrorOf([] { ParseRadioSpec("wifi"); }).find("unknown radio model"), npos);
//   EXPECT_EQ(ErrorOf([&] { c.Validate(); }), "");   // no error
//
// Returns "" when the callable returns normally, so a missing error fails any find(); any
// other exception type propagates (and fails the test with its own message).
#pragma once

#include <string>
#include <utility>

#include "counterswarm/common/check.h"

namespace counterswarm::testing {

template <class F>
std::string ErrorOf(F&& fn) {
  try {
    std::forward<F>(fn)();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace counterswarm::testing
