#include "counterswarm/world/config_file.h"

#include <cctype>
#include <string_view>

#include <fmt/format.h>

namespace counterswarm::world {
namespace {

bool IsWordChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// Position of `word` as a whole word of `text` at or after `from`; npos if none.
size_t FindWord(std::string_view text, std::string_view word, size_t from) {
  for (size_t p = text.find(word, from); p != std::string_view::npos; p = text.find(word, p + 1)) {
    const size_t end = p + word.size();
    const bool left = p == 0 || !IsWordChar(text[p - 1]) || !IsWordChar(word.front());
    const bool right = end == text.size() || !IsWordChar(text[end]) || !IsWordChar(word.back());
    if (left && right) return p;
  }
  return std::string_view::npos;
}

// A value of the table with its path: {"vehicles[1]", "camera", "width"}.
struct Leaf {
  std::vector<std::string> path;
  const toml::node* node;
};

void CollectLeaves(const toml::table& t, std::vector<std::string>* path, std::vector<Leaf>* out) {
  for (const auto& [k, v] : t) {
    const std::string key(k.str());
    if (const toml::table* sub = v.as_table()) {
      path->push_back(key);
      CollectLeaves(*sub, path, out);
      path->pop_back();
    } else if (const toml::array* arr = v.as_array();
               arr != nullptr && !arr->empty() && arr->is_array_of_tables()) {
      for (size_t i = 0; i < arr->size(); ++i) {
        path->push_back(key + "[" + std::to_string(i) + "]");
        CollectLeaves(*(*arr)[i].as_table(), path, out);
        path->pop_back();
      }
    } else {
      path->push_back(key);
      out->push_back({*path, &v});
      path->pop_back();
    }
  }
}

}  // namespace

std::string WhereKeyOf(const toml::table& table, const std::string& source,
                       const std::string& message) {
  if (message.rfind(source, 0) == 0) return "";
  std::vector<std::string> path;
  std::vector<Leaf> leaves;
  CollectLeaves(table, &path, &leaves);
  const Leaf* best = nullptr;
  size_t best_pos = std::string::npos;  // where the best path's last segment was found
  for (const Leaf& leaf : leaves) {
    size_t from = 0, pos = std::string::npos;
    bool found = true;
    for (const std::string& segment : leaf.path) {
      pos = FindWord(message, segment, from);
      if (pos == std::string::npos) {
        found = false;
        break;
      }
      from = pos + segment.size();
    }
    if (!found) continue;
    // The longest path wins; among equals the one named first (the message's subject).
    if (best == nullptr || leaf.path.size() > best->path.size() ||
        (leaf.path.size() == best->path.size() && pos < best_pos)) {
      best = &leaf;
      best_pos = pos;
    }
  }
  if (best == nullptr) return "";
  const toml::source_region& where = best->node->source();
  if (where.begin.line > 0 && where.path && *where.path == source) {
    return fmt::format("{}:{}: ", source, where.begin.line);
  }
  // toml++ copies carry no source position: the value was put there by ApplyOverride.
  if (where.begin.line == 0) return "--set: ";
  return "";
}

}  // namespace counterswarm::world
