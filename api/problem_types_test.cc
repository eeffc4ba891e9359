#include "api/problem_types.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace cleanmap::api {
namespace {

TEST(ProblemTypesTest, NamesAreUniqueAndEveryDefaultIsListedWithItsStatus) {
  std::set<std::string> names;
  for (const ProblemType& t : ProblemTypes()) {
    EXPECT_TRUE(names.insert(t.name).second) << t.name << " is listed twice";
    EXPECT_GE(t.status, 400) << t.name;
    EXPECT_FALSE(std::string(t.description).empty()) << t.name;
  }
  for (int status : {400, 401, 403, 404, 405, 408, 409, 413, 414, 415, 422, 431, 500, 503, 505}) {
    const ProblemType* t = FindProblemType(DefaultProblemName(status));
    ASSERT_NE(t, nullptr) << status;
    EXPECT_EQ(t->status, status) << t->name;
  }
  EXPECT_EQ(FindProblemType("no-such-thing"), nullptr);
  EXPECT_EQ(ProblemTypeUri("mission-ended"), "/api/v1/problems/mission-ended");
}

}  // namespace
}  // namespace cleanmap::api
