#include "detail/json_fields.h"

#include <cmath>
#include <unordered_set>
#include <vector>

namespace plots::detail {

namespace {

using json = nlohmann::json;

// `text` with control characters, quotes and backslashes escaped and
// invalid UTF-8 replaced: what quoted() puts between its quotes.
std::string escaped(const std::string& text) {
  const std::string json_string = json(text).dump(-1, ' ', false, json::error_handler_t::replace);
  // dump() escapes the C0 controls, double quotes and backslashes; DEL, the
  // C1 controls (U+0080 .. U+009F, which some terminals obey) and single
  // quotes are escaped here.
  std::string result;
  result.reserve(json_string.size());
  for (std::size_t i = 1; i + 1 < json_string.size(); ++i) {
    const auto byte = static_cast<unsigned char>(json_string[i]);
    const auto next = i + 2 < json_string.size() ? static_cast<unsigned char>(json_string[i + 1]) : 0;
    if (byte == '\\') {
      // dump()'s escapes are kept whole, except \" (a double quote needs
      // none between single quotes).
      if (json_string[i + 1] != '"') result += '\\';
      result += json_string[++i];
    } else if (byte == 0x7f) {
      result += "\\u007f";
    } else if (byte == 0xc2 && next >= 0x80 && next <= 0x9f) {
      static const char* const kHex = "0123456789abcdef";
      result += std::string("\\u00") + kHex[next >> 4] + kHex[next & 0xf];
      ++i;
    } else if (byte == '\'') {
      result += "\\'";
    } else {
      result += json_string[i];
    }
  }
  return result;
}

// A SAX pass over the text before the document is built, for what the
// DOM parser does not report: a key given twice in one object (the DOM keeps
// the last one silently), and, for syntax errors and numbers beyond double's
// range, the field being read. It keeps the path of the value being parsed:
// one frame per open object or array.
class CheckingHandler final : public nlohmann::json_sax<json> {
 public:
  explicit CheckingHandler(const std::string& source) : source_(source) {}

  bool null() override { return value_done(); }
  bool boolean(bool) override { return value_done(); }
  bool number_integer(number_integer_t) override { return value_done(); }
  bool number_unsigned(number_unsigned_t) override { return value_done(); }
  bool number_float(number_float_t, const string_t&) override { return value_done(); }
  bool string(string_t&) override { return value_done(); }
  bool binary(binary_t&) override { return value_done(); }

  bool start_object(std::size_t) override { return open(true); }
  bool key(string_t& name) override {
    Frame& frame = frames_.back();
    if (!frame.keys.insert(name).second) {
      frame.key = name;
      throw InputError(at(source_, path()) + " is given twice; every field may appear only once");
    }
    frame.key = name;
    return true;
  }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(false); }
  bool end_array() override { return close(); }

  bool parse_error(std::size_t position, const std::string& last_token, const nlohmann::detail::exception& error) override {
    const std::string field = path();
    const std::string byte = std::to_string(position);
    if (error.id == 406) {  // out_of_range: a number literal beyond double's range
      throw InputError(at(source_, field.empty() ? "(top level)" : field) + " at byte " + byte + ": the number " +
                       quoted(last_token) + " is beyond the range of a double (about 1.8e308)");
    }
    throw InputError(source_ + ": malformed JSON at byte " + byte +
                     (field.empty() ? std::string() : " (in field '" + escaped(field) + "')") + ": " +
                     escaped(error.what()));
  }

 private:
  struct Frame {
    bool object = false;
    std::unordered_set<std::string> keys;  // objects: the keys seen so far
    std::string key;                       // objects: the key of the value being read
    std::size_t index = 0;                 // arrays: the index of the value being read
  };

  bool open(bool object) {
    if (frames_.size() >= kMaxJsonDepth) {
      throw InputError(at(source_, path().empty() ? "(top level)" : path()) + " nests objects and arrays deeper than " +
                       std::to_string(kMaxJsonDepth) + " levels");
    }
    frames_.emplace_back();
    frames_.back().object = object;
    return true;
  }
  bool close() {
    frames_.pop_back();
    return value_done();
  }
  bool value_done() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
    return true;
  }

  // "recipes[2].ingredients.wood": where the value being read sits.
  std::string path() const {
    std::string text;
    for (const Frame& frame : frames_) {
      if (frame.object) {
        if (!frame.key.empty()) text += (text.empty() ? "" : ".") + frame.key;
      } else {
        text = indexed(text, frame.index);
      }
    }
    return text;
  }

  const std::string& source_;
  std::vector<Frame> frames_;
};

std::string type_name(const json& value) {
  if (value.is_number_integer()) return "integer";
  if (value.is_number()) return "number";
  return value.type_name();
}

[[noreturn]] void mistyped(const json& value, const std::string& source, const std::string& field,
                           const std::string& expected) {
  throw InputError(at(source, field) + " must be " + expected + ", found " + type_name(value));
}

[[noreturn]] void out_of_range(const json& value, const std::string& source, const std::string& field,
                               const std::string& range) {
  throw InputError(at(source, field) + " is " + value.dump() + ", outside the range " + range);
}

// A number that is a whole value but was read as a double because it does
// not fit 64 bits (99999999999999999999, 1e30).
bool whole_number_beyond_64_bits(const json& value) {
  if (!value.is_number_float()) return false;
  const double number = value.get<double>();
  return std::isfinite(number) && number == std::floor(number) && std::fabs(number) >= 9.2e18;
}

// Empties `value` bottom-up: a swapped-out container holds only emptied
// children and scalars, whose destruction allocates nothing.
void empty_without_allocating(json& value) noexcept {
  if (value.is_array()) {
    json::array_t& items = value.get_ref<json::array_t&>();
    for (json& item : items) empty_without_allocating(item);
    json::array_t().swap(items);
  } else if (value.is_object()) {
    json::object_t& fields = value.get_ref<json::object_t&>();
    for (auto& field : fields) empty_without_allocating(field.second);
    json::object_t().swap(fields);
  }
}

}  // namespace

JsonDocument::~JsonDocument() { empty_without_allocating(value_); }

JsonDocument parse_json(const std::string& text, const std::string& source) {
  CheckingHandler checker(source);
  json::sax_parse(text, &checker);  // throws InputError on every problem it finds
  try {
    return JsonDocument(json::parse(text));
  } catch (const json::exception& e) {
    // The checking pass accepted the text, so the parser cannot refuse it.
    throw Error(source + ": JSON accepted by the check but refused by the parser: " + escaped(e.what()));
  }
}

std::string quoted(const std::string& text) { return "'" + escaped(text) + "'"; }

std::string at(const std::string& source, const std::string& field) {
  return escaped(source) + ": field '" + escaped(field) + "'";
}

std::string indexed(const std::string& field, std::size_t index) {
  return field + "[" + std::to_string(index) + "]";
}

const json& require(const json& object, const std::string& field, const std::string& source,
                    const std::string& where) {
  const std::string full = where.empty() ? field : where + "." + field;
  auto it = object.find(field);
  if (it == object.end()) throw InputError(at(source, full) + " is missing");
  return *it;
}

void expect_known_fields(const json& object, const std::vector<std::string>& known, const std::string& source,
                         const std::string& where) {
  for (const auto& member : object.items()) {
    bool is_known = false;
    for (const std::string& name : known) is_known = is_known || member.key() == name;
    if (is_known) continue;
    std::string names;
    for (const std::string& name : known) names += (names.empty() ? "" : ", ") + name;
    const std::string field = where.empty() ? member.key() : where + "." + member.key();
    throw InputError(at(source, field) + " is not a known field here; known fields: " + names);
  }
}

void expect_array(const json& value, const std::string& source, const std::string& field) {
  if (!value.is_array()) mistyped(value, source, field, "an array");
}

void expect_object(const json& value, const std::string& source, const std::string& field) {
  if (!value.is_object()) mistyped(value, source, field, "an object");
}

std::string expect_string(const json& value, const std::string& source, const std::string& field) {
  if (!value.is_string()) mistyped(value, source, field, "a string");
  return value.get<std::string>();
}

long long expect_integer(const json& value, const std::string& source, const std::string& field, long long minimum,
                         long long maximum) {
  const std::string range = std::to_string(minimum) + " .. " + std::to_string(maximum);
  if (whole_number_beyond_64_bits(value)) out_of_range(value, source, field, range);
  if (!value.is_number_integer()) mistyped(value, source, field, "an integer");
  if (value.is_number_unsigned()) {
    // Read as unsigned: compare as unsigned, so 2^64 - 1 is never seen as -1.
    const auto number = value.get<std::uint64_t>();
    if (maximum < 0 || number > static_cast<std::uint64_t>(maximum)) out_of_range(value, source, field, range);
    if (minimum > 0 && number < static_cast<std::uint64_t>(minimum)) out_of_range(value, source, field, range);
    return static_cast<long long>(number);
  }
  const auto number = value.get<std::int64_t>();
  if (number < minimum || number > maximum) out_of_range(value, source, field, range);
  return static_cast<long long>(number);
}

std::uint64_t expect_unsigned(const json& value, const std::string& source, const std::string& field) {
  const std::string range = "0 .. 18446744073709551615";
  if (whole_number_beyond_64_bits(value)) out_of_range(value, source, field, range);
  if (!value.is_number_integer()) mistyped(value, source, field, "an integer");
  if (value.is_number_unsigned()) return value.get<std::uint64_t>();
  if (value.get<std::int64_t>() < 0) out_of_range(value, source, field, range);
  return static_cast<std::uint64_t>(value.get<std::int64_t>());
}

double expect_number(const json& value, const std::string& source, const std::string& field) {
  if (!value.is_number()) mistyped(value, source, field, "a number");
  return value.get<double>();
}

}  // namespace plots::detail
