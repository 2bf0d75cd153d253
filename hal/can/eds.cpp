#include "hal/can/eds.hpp"

#include <ini.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

namespace jointd::can {
namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

bool all_hex(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isxdigit(c) != 0; });
}

unsigned hex(std::string_view s) {
  unsigned v = 0;
  std::from_chars(s.data(), s.data() + s.size(), v, 16);
  return v;
}

// The keys of one section, names in lower case; in file order of the sections.
struct Section {
  std::string name;
  std::map<std::string, std::string> keys;
};

struct Reader {
  std::vector<Section> sections;
};

int on_key(void* user, const char* section, const char* name, const char* value) {
  auto& r = *static_cast<Reader*>(user);
  auto it = std::find_if(r.sections.begin(), r.sections.end(), [&](const Section& s) { return s.name == section; });
  if (it == r.sections.end()) it = r.sections.insert(r.sections.end(), Section{section, {}});
  it->keys[lower(name)] = value;
  return 1;
}

constexpr std::array<std::pair<std::string_view, EdsAccess>, 6> kAccess{{
    {"ro", EdsAccess::ro},
    {"wo", EdsAccess::wo},
    {"rw", EdsAccess::rw},
    {"rwr", EdsAccess::rwr},
    {"rww", EdsAccess::rww},
    {"const", EdsAccess::const_value},
}};

std::optional<std::uint32_t> number(std::string_view s) noexcept {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  if (s.empty()) return std::nullopt;
  int base = 10;
  if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
    base = 16;
    s.remove_prefix(2);
  } else if (s.size() > 1 && s[0] == '0') {
    base = 8;
    s.remove_prefix(1);
  }
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v, base);
  if (ec != std::errc{} || end != s.data() + s.size() || v > 0xFFFFFFFFu) return std::nullopt;
  return static_cast<std::uint32_t>(v);
}

// A key of an object's section; throws naming the file and section when it is missing.
const std::string& required(const Section& s, const std::string& key, const std::string& file) {
  const auto it = s.keys.find(key);
  if (it == s.keys.end())
    throw EdsError(file + ": [" + s.name + "]: no " + key +
                   "; every object entry needs ParameterName, DataType and AccessType (CiA 306)");
  return it->second;
}

EdsEntry entry_of(const Section& s, std::uint16_t index, std::uint8_t sub, const std::string& file) {
  EdsEntry e;
  e.index = index;
  e.sub_index = sub;
  e.section = s.name;
  e.name = s.keys.contains("parametername") ? s.keys.at("parametername") : "";
  const std::string& type = required(s, "datatype", file);
  const auto t = number(type);
  if (!t || *t > 0xFFFF)
    throw EdsError(file + ": [" + s.name + "]: DataType '" + type + "' is not a data type number (e.g. 0x0007)");
  e.data_type = static_cast<std::uint16_t>(*t);
  const std::string access = lower(required(s, "accesstype", file));
  const auto a = std::find_if(kAccess.begin(), kAccess.end(), [&](const auto& p) { return p.first == access; });
  if (a == kAccess.end())
    throw EdsError(file + ": [" + s.name + "]: AccessType '" + s.keys.at("accesstype") +
                   "'; allowed: ro, wo, rw, rwr, rww, const");
  e.access = a->second;
  if (const auto m = s.keys.find("pdomapping"); m != s.keys.end()) {
    const auto v = number(m->second);
    if (!v || *v > 1) throw EdsError(file + ": [" + s.name + "]: PDOMapping '" + m->second + "'; allowed: 0 or 1");
    e.pdo_mapping = *v == 1;
  }
  if (const auto d = s.keys.find("defaultvalue"); d != s.keys.end()) e.default_value = d->second;
  return e;
}

std::uint8_t pdo_count(const Section& s, const char* key, const std::string& file) {
  const auto it = s.keys.find(lower(key));
  if (it == s.keys.end()) return 0;
  const auto v = number(it->second);
  if (!v || *v > 512)
    throw EdsError(file + ": [DeviceInfo]: " + key + " '" + it->second + "' is not a PDO count (0..512)");
  return static_cast<std::uint8_t>(std::min<std::uint32_t>(*v, 255));
}

}  // namespace

const EdsEntry* Eds::find(std::uint16_t index, std::uint8_t sub_index) const noexcept {
  const auto it = std::find_if(entries.begin(), entries.end(),
                               [&](const EdsEntry& e) { return e.index == index && e.sub_index == sub_index; });
  return it == entries.end() ? nullptr : &*it;
}

bool Eds::has(std::uint16_t index) const noexcept {
  return std::any_of(entries.begin(), entries.end(), [&](const EdsEntry& e) { return e.index == index; });
}

Eds parse_eds(std::string_view text, std::string file) {
  Reader reader;
  const std::string copy(text);
  const int line = ini_parse_string(copy.c_str(), on_key, &reader);
  if (line != 0)
    throw EdsError(file + ":" + std::to_string(line) +
                   ": not an INI line (expected [section], key=value or a ; comment)");
  Eds eds;
  eds.file = std::move(file);
  for (const Section& s : reader.sections) {
    const std::string name = lower(s.name);
    if (name == "deviceinfo") {
      eds.rx_pdos = pdo_count(s, "NrOfRXPDO", eds.file);
      eds.tx_pdos = pdo_count(s, "NrOfTXPDO", eds.file);
      continue;
    }
    if (name.size() == 4 && all_hex(name)) {
      if (s.keys.contains("subnumber")) continue;  // a RECORD or ARRAY: its entries are [XXXXsubN]
      eds.entries.push_back(entry_of(s, static_cast<std::uint16_t>(hex(name)), 0, eds.file));
      continue;
    }
    if (name.size() > 7 && name.size() <= 9 && all_hex(name.substr(0, 4)) && name.substr(4, 3) == "sub" &&
        all_hex(name.substr(7))) {
      const unsigned sub = hex(name.substr(7));
      if (sub > 0xFF) throw EdsError(eds.file + ": [" + s.name + "]: sub-index above 0xFF");
      eds.entries.push_back(
          entry_of(s, static_cast<std::uint16_t>(hex(name.substr(0, 4))), static_cast<std::uint8_t>(sub), eds.file));
    }
  }
  return eds;
}

Eds load_eds(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw EdsError(path + ": cannot be read (expected the drive's EDS file, CiA 306)");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_eds(text.str(), path);
}

unsigned data_type_bits(std::uint16_t data_type) noexcept {
  switch (data_type) {
    case 0x0001: return 1;   // BOOLEAN
    case 0x0002: return 8;   // INTEGER8
    case 0x0003: return 16;  // INTEGER16
    case 0x0004: return 32;  // INTEGER32
    case 0x0005: return 8;   // UNSIGNED8
    case 0x0006: return 16;  // UNSIGNED16
    case 0x0007: return 32;  // UNSIGNED32
    case 0x0008: return 32;  // REAL32
    case 0x0010: return 24;  // INTEGER24
    case 0x0011: return 64;  // REAL64
    case 0x0015: return 64;  // INTEGER64
    case 0x0016: return 24;  // UNSIGNED24
    case 0x001B: return 64;  // UNSIGNED64
    default: return 0;
  }
}

std::string_view to_string(EdsAccess access) noexcept {
  for (const auto& [name, a] : kAccess)
    if (a == access) return name;
  return "?";
}

bool writable(EdsAccess a) noexcept {
  return a == EdsAccess::rw || a == EdsAccess::rww || a == EdsAccess::rwr || a == EdsAccess::wo;
}

bool readable(EdsAccess a) noexcept { return a != EdsAccess::wo; }

std::optional<std::uint32_t> default_number(std::string_view value, NodeId node) noexcept {
  std::string s;
  s.reserve(value.size());
  for (const char c : value) s.push_back(static_cast<char>(std::toupper(static_cast<unsigned char>(c))));
  std::uint32_t add = 0;
  for (const std::string_view token :
       {std::string_view("$NODEID+"), std::string_view("+$NODEID"), std::string_view("$NODEID")}) {
    if (const auto at = s.find(token); at != std::string::npos) {
      s.erase(at, token.size());
      add = node.value();
      break;
    }
  }
  if (add != 0 && s.find_first_not_of(' ') == std::string::npos) return add;
  const auto n = number(s);
  if (!n) return std::nullopt;
  return *n + add;
}

}  // namespace jointd::can
