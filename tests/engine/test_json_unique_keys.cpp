// parse_json_unique_keys: a key given twice in one object is an error naming its path; the same key in different
// objects, and every valid document, parse as nlohmann::json::parse does.
#include <gtest/gtest.h>

#include "engine/common/errors.hpp"
#include "engine/model/json_unique_keys.hpp"

namespace nnm {
namespace {

std::string duplicate_path(std::string_view text) {
  try {
    parse_json_unique_keys(text);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("appears twice"), std::string::npos) << e.what();
    return e.field();
  }
  ADD_FAILURE() << "no error for " << text;
  return "";
}

TEST(JsonUniqueKeys, ARepeatedKeyIsRefusedWithItsPath) {
  EXPECT_EQ(duplicate_path(R"({"duration": 1e9, "duration": 1})"), "duration");
  EXPECT_EQ(duplicate_path(R"({"torque_limit_Nm": {"elbow": 1, "elbow": 2}})"), "torque_limit_Nm.elbow");
  EXPECT_EQ(duplicate_path(R"({"presets": [{"name": "a"}, {"name": "b", "sigma_deg": 5, "name": "c"}]})"),
            "presets[1].name");
  EXPECT_EQ(duplicate_path(R"({"a": [[1, 2], [3, {"k": 0, "k": 1}]]})"), "a[1][1].k");
}

TEST(JsonUniqueKeys, ValidDocumentsParseAsNlohmannDoes) {
  for (const char* text : {R"({"a": {"k": 1}, "b": {"k": 2}, "k": [1, {"k": 3}]})", "[1, 2, {}]", "3.5", R"("s")",
                           R"({"presets": [{"name": "a"}, {"name": "b"}]})"})
    EXPECT_EQ(parse_json_unique_keys(text), nlohmann::json::parse(text)) << text;
  EXPECT_THROW(parse_json_unique_keys("{\"a\": "), nlohmann::json::parse_error);
}

}  // namespace
}  // namespace nnm
