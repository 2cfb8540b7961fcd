#pragma once
/// Option fields described once. Every options struct has a table (`S::fields()`) that names each
/// field, says what it means and how it is read and printed; that one description drives the
/// command line (`--set key=value`, named flags, their help), the options section of the reports
/// and the JSON echo written beside every result.
///
/// Keys are dotted paths through nested structs, e.g. `stomp.seed_timing` for the StompOptions an
/// ExperimentOptions holds. Values are text: numbers as C++ reads them, booleans true/false (also
/// 1/0, yes/no, on/off), enums by their EnumNames table, lists comma-separated.
///
/// Profiles: `Profile::original_2016` selects, in every struct that has one, the behaviour of the
/// authors' 2016 code where this project's default differs (docs/decisions.md says why each
/// differs). A struct offers it as `static S original_2016()`.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "reachcast/core/enum_names.hpp"
#include "reachcast/core/error.hpp"

namespace reachcast {

/// Named sets of option values.
enum class Profile { defaults, original_2016 };
template <>
struct EnumNames<Profile> {
  static constexpr std::array<std::pair<Profile, std::string_view>, 2> values{
      {{Profile::defaults, "default"}, {Profile::original_2016, "original-2016"}}};
};

/// How a value is written in JSON.
enum class OptionKind { number, boolean, text, list };

/// Reading and printing of one value type. Specialised for the scalar types, strings, enums with
/// an EnumNames table and lists; other modules specialise it for their own types.
template <class T, class Enable = void>
struct OptionValue;

template <>
struct OptionValue<bool> {
  static constexpr OptionKind kind = OptionKind::boolean;
  static std::string format(bool v) { return v ? "true" : "false"; }
  static bool parse(std::string_view text, std::string_view key);
};
template <>
struct OptionValue<int> {
  static constexpr OptionKind kind = OptionKind::number;
  static std::string format(int v) { return std::to_string(v); }
  static int parse(std::string_view text, std::string_view key);
};
template <>
struct OptionValue<long> {
  static constexpr OptionKind kind = OptionKind::number;
  static std::string format(long v) { return std::to_string(v); }
  static long parse(std::string_view text, std::string_view key);
};
template <>
struct OptionValue<std::uint64_t> {
  static constexpr OptionKind kind = OptionKind::number;
  static std::string format(std::uint64_t v) { return std::to_string(v); }
  static std::uint64_t parse(std::string_view text, std::string_view key);
};
template <>
struct OptionValue<double> {
  static constexpr OptionKind kind = OptionKind::number;
  /// Shortest text that reads back to the same double.
  static std::string format(double v);
  /// Finite numbers only.
  static double parse(std::string_view text, std::string_view key);
};
template <>
struct OptionValue<std::string> {
  static constexpr OptionKind kind = OptionKind::text;
  static std::string format(const std::string& v) { return v; }
  static std::string parse(std::string_view text, std::string_view) { return std::string(text); }
};
template <NamedEnum E>
struct OptionValue<E> {
  static constexpr OptionKind kind = OptionKind::text;
  static std::string format(E v) { return to_string(v); }
  static E parse(std::string_view text, std::string_view key) { return parse_enum<E>(text, key); }
};
template <>
struct OptionValue<std::vector<double>> {
  static constexpr OptionKind kind = OptionKind::list;
  static std::string format(const std::vector<double>& v);
  static std::vector<double> parse(std::string_view text, std::string_view key);
};
template <>
struct OptionValue<std::vector<std::string>> {
  static constexpr OptionKind kind = OptionKind::list;
  static std::string format(const std::vector<std::string>& v);
  static std::vector<std::string> parse(std::string_view text, std::string_view key);
};
/// name=value pairs separated by commas, e.g. "obstacle/penetration=1000".
template <>
struct OptionValue<std::map<std::string, double>> {
  static constexpr OptionKind kind = OptionKind::list;
  static std::string format(const std::map<std::string, double>& v);
  static std::map<std::string, double> parse(std::string_view text, std::string_view key);
};

/// One field's value as the table prints it.
struct OptionLine {
  std::string key;    ///< dotted path, e.g. "stomp.seed_timing"
  std::string value;  ///< as text (OptionValue::format)
  std::string help;
  OptionKind kind = OptionKind::text;
  bool is_default = true;  ///< equal to the reference struct's value
};

/// A command-line flag bound to a field: `--runs N`, or a switch that sets a boolean.
struct OptionFlag {
  enum class Style { value, sets_true, sets_false };
  std::string name;  ///< e.g. "--runs", "--no-replan-rows"; empty: no flag
  Style style = Style::value;
};

/// A flagged field, for registering the flag: the field's key, help and flag.
struct FlaggedField {
  std::string key, help;
  OptionFlag flag;
};

/// The description of the fields of options struct S.
template <class S>
class OptionTable {
 public:
  /// A field of type T at `member`.
  template <class T>
  OptionTable& field(std::string name, T S::*member, std::string help) {
    Entry e;
    e.name = std::move(name);
    e.help = std::move(help);
    e.set = [member](S& s, std::string_view rest, std::string_view text, const std::string& key) {
      check_option(rest.empty(), "option '", key, "': ", "not a group of options");
      s.*member = OptionValue<T>::parse(text, key);
    };
    e.list = [member, help = e.help](const S& s, const S& reference, const std::string& key,
                                     std::vector<OptionLine>* out) {
      OptionLine line;
      line.key = key;
      line.value = OptionValue<T>::format(s.*member);
      line.help = help;
      line.kind = OptionValue<T>::kind;
      line.is_default = line.value == OptionValue<T>::format(reference.*member);
      out->push_back(std::move(line));
    };
    entries_.push_back(std::move(e));
    return *this;
  }

  /// The fields of a nested options struct N (its own N::fields() table) under `name`; the keys in
  /// `hidden` are left out (fields the enclosing struct sets itself).
  template <class N>
  OptionTable& nested(std::string name, N S::*member, std::vector<std::string> hidden = {}) {
    Entry e;
    e.name = std::move(name);
    e.is_group = true;
    e.set = [member, hidden](S& s, std::string_view rest, std::string_view text,
                             const std::string& key) {
      check_option(!rest.empty(), "option '", key, "': a group of options, expected ", key,
                   ".<field>");
      for (const auto& h : hidden) {
        check_option(rest != h, "option '", key, ".", rest,
                     "': set by the enclosing options, not settable here");
      }
      N::fields().set_path(&(s.*member), rest, text, key);
    };
    e.list = [member, hidden](const S& s, const S& reference, const std::string& key,
                              std::vector<OptionLine>* out) {
      std::vector<OptionLine> lines = N::fields().lines(s.*member, reference.*member, key);
      for (auto& line : lines) {
        bool skip = false;
        for (const auto& h : hidden) skip = skip || line.key == key + "." + h;
        if (!skip) out->push_back(std::move(line));
      }
    };
    entries_.push_back(std::move(e));
    return *this;
  }

  /// A command-line flag for the field `key` (dotted, possibly in a nested struct). Flags belong
  /// to the table of the command's own options struct: nested tables' flags are not inherited.
  OptionTable& flag(std::string key, OptionFlag flag) {
    flags_.push_back({std::move(key), std::move(flag)});
    return *this;
  }

  /// Sets the field named by the dotted `key` from text.
  /// @throws OptionError naming the key and the text: an unknown key (listing this table's
  /// names), a value the field's type does not read, a key that is a group.
  void set(S* options, std::string_view key, std::string_view text) const {
    set_path(options, key, text, std::string());
  }

  /// Every field with its value, in table order, keys prefixed by `prefix.`; is_default compares
  /// with `reference` (normally the struct's defaults).
  std::vector<OptionLine> lines(const S& options,
                                const S& reference,
                                const std::string& prefix = {}) const {
    std::vector<OptionLine> out;
    for (const auto& e : entries_) e.list(options, reference, join(prefix, e.name), &out);
    return out;
  }

  /// The fields that have a command-line flag, with their help (from a default struct).
  std::vector<FlaggedField> flagged() const {
    const S defaults{};
    const std::vector<OptionLine> all = lines(defaults, defaults);
    std::vector<FlaggedField> out;
    for (const auto& [key, flag] : flags_) {
      std::string help;
      for (const auto& line : all) {
        if (line.key == key) help = line.help;
      }
      out.push_back({key, help, flag});
    }
    return out;
  }

  /// set() with the path's already-read part `parent` (for messages).
  void set_path(S* options,
                std::string_view path,
                std::string_view text,
                const std::string& parent) const {
    const auto dot = path.find('.');
    const std::string_view head = path.substr(0, dot);
    const std::string_view rest = dot == std::string_view::npos ? "" : path.substr(dot + 1);
    for (const auto& e : entries_) {
      if (e.name == head) {
        e.set(*options, rest, text, join(parent, std::string(head)));
        return;
      }
    }
    std::string names;
    for (const auto& e : entries_) {
      names += (names.empty() ? "" : ", ") + e.name + (e.is_group ? ".*" : "");
    }
    throw OptionError(detail::concat("option '", excerpt(join(parent, std::string(path))),
                                     "' is not known, expected one of ",
                                     parent.empty() ? "" : parent + ".", "{", names, "}"));
  }

 private:
  static std::string join(const std::string& prefix, const std::string& name) {
    return prefix.empty() ? name : prefix + "." + name;
  }

  struct Entry {
    std::string name, help;
    bool is_group = false;
    std::function<void(S&, std::string_view, std::string_view, const std::string&)> set;
    std::function<void(const S&, const S&, const std::string&, std::vector<OptionLine>*)> list;
  };
  std::vector<Entry> entries_;
  std::vector<std::pair<std::string, OptionFlag>> flags_;
};

/// Applies "key=value" to `options` through S::fields(). @throws OptionError for text without
/// '=' or a bad key or value.
template <class S>
void set_option(S* options, std::string_view assignment) {
  const auto eq = assignment.find('=');
  check_option(eq != std::string_view::npos && eq > 0, "--set '", excerpt(assignment),
               "': expected key=value, e.g. stomp.seed_timing=uniform");
  S::fields().set(options, assignment.substr(0, eq), assignment.substr(eq + 1));
}

/// The struct's defaults, or its original_2016() for Profile::original_2016.
template <class S>
S options_for(Profile profile) {
  if constexpr (requires { S::original_2016(); }) {
    if (profile == Profile::original_2016) return S::original_2016();
  }
  return S{};
}

/// Every field of `options` with its value (is_default against `reference`).
template <class S>
std::vector<OptionLine> option_lines(const S& options, const S& reference = S{}) {
  return S::fields().lines(options, reference);
}

/// The lines as one JSON object, nested by the dotted keys (numbers and booleans unquoted, lists
/// as arrays of their comma-separated items), indented by `indent` spaces per level.
std::string options_json(const std::vector<OptionLine>& lines, int indent = 2);

}  // namespace reachcast
