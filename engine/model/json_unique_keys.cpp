#include "engine/model/json_unique_keys.hpp"

#include <set>
#include <string>
#include <vector>

#include "engine/common/errors.hpp"

namespace nnm {
namespace {

// One open object or array of the document being parsed.
struct OpenContainer {
  bool object = true;
  std::set<std::string> keys;  // objects: the keys seen so far
  std::string key;             // objects: the member being parsed
  long index = -1;             // arrays: the element being parsed
};

std::string path_of(const std::vector<OpenContainer>& open) {
  std::string path;
  for (const OpenContainer& c : open) {
    if (c.object && !c.key.empty()) path += (path.empty() ? "" : ".") + c.key;
    if (!c.object && c.index >= 0) path += "[" + std::to_string(c.index) + "]";
  }
  return path;
}

void count_element(std::vector<OpenContainer>& open) {
  if (!open.empty() && !open.back().object) ++open.back().index;
}

}  // namespace

nlohmann::json parse_json_unique_keys(std::string_view text) {
  using Event = nlohmann::json::parse_event_t;
  std::vector<OpenContainer> open;
  const auto check = [&open](int /*depth*/, Event event, nlohmann::json& parsed) {
    switch (event) {
      case Event::object_start: count_element(open); open.emplace_back().object = true; break;
      case Event::array_start: count_element(open); open.emplace_back().object = false; break;
      case Event::object_end:
      case Event::array_end: open.pop_back(); break;
      case Event::key: {
        OpenContainer& object = open.back();
        object.key = parsed.get<std::string>();
        if (!object.keys.insert(object.key).second)
          throw InputError(path_of(open), "appears twice in one object: each key may be given once");
        break;
      }
      case Event::value: count_element(open); break;
    }
    return true;
  };
  return nlohmann::json::parse(text, check);
}

}  // namespace nnm
