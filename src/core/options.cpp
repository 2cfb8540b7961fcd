#include "reachcast/core/options.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>

namespace reachcast {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view text, char delimiter) {
  std::vector<std::string_view> parts;
  if (trim(text).empty()) return parts;
  std::size_t begin = 0;
  while (true) {
    const auto end = text.find(delimiter, begin);
    parts.push_back(trim(text.substr(begin, end - begin)));
    if (end == std::string_view::npos) break;
    begin = end + 1;
  }
  return parts;
}

[[noreturn]] void bad_value(std::string_view key, std::string_view text, const char* expected) {
  throw OptionError(
      detail::concat("option '", key, "': '", excerpt(text), "', expected ", expected));
}

template <class Integer>
Integer parse_integer(std::string_view text, std::string_view key, const char* expected) {
  const std::string_view t = trim(text);
  Integer value{};
  const char* end = t.data() + t.size();
  const auto [ptr, ec] = std::from_chars(t.data(), end, value);
  if (t.empty() || ec != std::errc() || ptr != end) bad_value(key, text, expected);
  return value;
}

std::string json_string(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buffer[8];
          std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
          out += buffer;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string json_scalar(std::string_view value, OptionKind kind) {
  if (kind == OptionKind::number || kind == OptionKind::boolean) return std::string(value);
  return json_string(value);
}

// A tree of the dotted keys, children in first-seen order.
struct Node {
  std::string name;
  const OptionLine* line = nullptr;
  std::vector<Node> children;

  Node& child(const std::string& key) {
    for (auto& c : children) {
      if (c.name == key) return c;
    }
    children.push_back(Node{key, nullptr, {}});
    return children.back();
  }
};

void write_node(const Node& node, int depth, int indent, std::string* out) {
  const std::string pad(std::size_t(depth * indent), ' ');
  const std::string inner(std::size_t((depth + 1) * indent), ' ');
  *out += "{\n";
  for (std::size_t i = 0; i < node.children.size(); ++i) {
    const Node& c = node.children[i];
    *out += inner + json_string(c.name) + ": ";
    if (c.line == nullptr) {
      write_node(c, depth + 1, indent, out);
    } else if (c.line->kind == OptionKind::list) {
      *out += "[";
      const auto items = split(c.line->value, ',');
      for (std::size_t k = 0; k < items.size(); ++k) {
        if (k > 0) *out += ", ";
        // Items of numeric lists are numbers; other items (names, name=value) are strings.
        double unused = 0;
        const auto [p, ec] =
            std::from_chars(items[k].data(), items[k].data() + items[k].size(), unused);
        const bool number = ec == std::errc() && p == items[k].data() + items[k].size();
        *out += number ? std::string(items[k]) : json_string(items[k]);
      }
      *out += "]";
    } else {
      *out += json_scalar(c.line->value, c.line->kind);
    }
    *out += i + 1 < node.children.size() ? ",\n" : "\n";
  }
  *out += pad + "}";
}

}  // namespace

bool OptionValue<bool>::parse(std::string_view text, std::string_view key) {
  const std::string_view t = trim(text);
  if (t == "true" || t == "1" || t == "yes" || t == "on") return true;
  if (t == "false" || t == "0" || t == "no" || t == "off") return false;
  bad_value(key, text, "true or false");
}

int OptionValue<int>::parse(std::string_view text, std::string_view key) {
  return parse_integer<int>(text, key, "an integer");
}

long OptionValue<long>::parse(std::string_view text, std::string_view key) {
  return parse_integer<long>(text, key, "an integer");
}

std::uint64_t OptionValue<std::uint64_t>::parse(std::string_view text, std::string_view key) {
  return parse_integer<std::uint64_t>(text, key, "an integer from 0 to 18446744073709551615");
}

std::string OptionValue<double>::format(double v) {
  char buffer[40];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof buffer, "%.*g", precision, v);
    if (std::strtod(buffer, nullptr) == v) break;
  }
  return buffer;
}

double OptionValue<double>::parse(std::string_view text, std::string_view key) {
  const std::string t(trim(text));
  char* end = nullptr;
  const double v = t.empty() ? 0.0 : std::strtod(t.c_str(), &end);
  if (t.empty() || end != t.c_str() + t.size() || !std::isfinite(v)) {
    bad_value(key, text, "a finite number");
  }
  return v;
}

std::string OptionValue<std::vector<double>>::format(const std::vector<double>& v) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    out += (i ? "," : "") + OptionValue<double>::format(v[i]);
  }
  return out;
}

std::vector<double> OptionValue<std::vector<double>>::parse(std::string_view text,
                                                            std::string_view key) {
  std::vector<double> out;
  for (const auto part : split(text, ',')) out.push_back(OptionValue<double>::parse(part, key));
  return out;
}

std::string OptionValue<std::vector<std::string>>::format(const std::vector<std::string>& v) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? "," : "") + v[i];
  return out;
}

std::vector<std::string> OptionValue<std::vector<std::string>>::parse(std::string_view text,
                                                                      std::string_view key) {
  std::vector<std::string> out;
  for (const auto part : split(text, ',')) {
    if (part.empty()) bad_value(key, text, "a comma-separated list without empty items");
    out.emplace_back(part);
  }
  return out;
}

std::string OptionValue<std::map<std::string, double>>::format(
    const std::map<std::string, double>& v) {
  std::string out;
  for (const auto& [name, value] : v) {
    out += (out.empty() ? "" : ",") + name + "=" + OptionValue<double>::format(value);
  }
  return out;
}

std::map<std::string, double> OptionValue<std::map<std::string, double>>::parse(
    std::string_view text, std::string_view key) {
  std::map<std::string, double> out;
  for (const auto part : split(text, ',')) {
    const auto eq = part.find('=');
    if (eq == std::string_view::npos || eq == 0) {
      bad_value(key, text, "comma-separated name=value pairs");
    }
    out[std::string(trim(part.substr(0, eq)))] =
        OptionValue<double>::parse(part.substr(eq + 1), key);
  }
  return out;
}

std::string options_json(const std::vector<OptionLine>& lines, int indent) {
  Node root;
  for (const auto& line : lines) {
    Node* node = &root;
    for (const auto part : split(line.key, '.')) node = &node->child(std::string(part));
    node->line = &line;
  }
  std::string out;
  write_node(root, 0, indent, &out);
  return out;
}

}  // namespace reachcast
