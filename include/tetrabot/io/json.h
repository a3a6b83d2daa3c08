// Strict JSON reading: a key written twice in one object is refused.
// nlohmann's parser keeps the last of two equal keys and drops the other
// silently; every reader of a file parses through ParseJson instead.
#pragma once

#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "tetrabot/io/error.h"

namespace tetrabot::io {

// The JSON of `text` (as J: nlohmann::json, or ordered_json to keep the
// file's key order). Throws io::InputError "SOURCE: key 'k' appears twice
// (in 'a.b')" for a duplicated key, "SOURCE: malformed JSON: a number beyond
// the range of a double (...)" for a number such as 1e400, and J::parse_error
// for text that is not JSON (each reader words that one itself).
template <class J = nlohmann::json>
J ParseJson(const std::string& text, const std::string& source) {
  using Event = typename J::parse_event_t;
  // one frame per open object or array: its keys so far, its path, its last key
  struct Frame {
    bool object = false;
    std::set<std::string> keys;
    std::string path;
    std::string last;
  };
  std::vector<Frame> open;
  // (a number beyond a double's range is the parser's out_of_range, not its
  // parse_error: it is refused here, as a duplicated key)
  try {
    return J::parse(text, [&](int, Event event, J& parsed) {
      switch (event) {
        case Event::object_start:
        case Event::array_start: {
          Frame f;
          f.object = event == Event::object_start;
          if (!open.empty()) {
            const Frame& up = open.back();
            f.path = !up.object         ? up.path + "[]"
                     : up.path.empty() ? up.last
                                       : up.path + "." + up.last;
          }
          open.push_back(std::move(f));
          break;
        }
        case Event::object_end:
        case Event::array_end:
          if (!open.empty()) open.pop_back();
          break;
        case Event::key: {
          Frame& f = open.back();
          f.last = parsed.template get<std::string>();
          if (!f.keys.insert(f.last).second) {
            throw InputError(source + ": key '" + f.last + "' appears twice" +
                             (f.path.empty() ? std::string() : " (in '" + f.path + "')"));
          }
          break;
        }
        case Event::value:
          break;
      }
      return true;
    });
  } catch (const typename J::out_of_range& e) {
    throw InputError(source + ": malformed JSON: a number beyond the range of a double (" +
                     e.what() + ")");
  }
}

}  // namespace tetrabot::io
