// Reading a study file (study_file.hpp): [study] and its [[group]]s, expanded into cases.
#include "config/study_file.hpp"

#include <algorithm>
#include <cctype>
#include <regex>
#include <set>

#include "config/site_config.hpp"
#include "config/site_schema.hpp"
#include "config/toml_file.hpp"

namespace runout::config {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t most_cases = 10000;

int line_of(const toml::value& value) { return static_cast<int>(value.location().line()); }

// Ids are ASCII (letters, digits, '.', '_', '-'; checked before this is asked).
bool same_ignoring_case(const std::string& a, const std::string& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                    [](unsigned char x, unsigned char y) { return std::tolower(x) == std::tolower(y); });
}

// A table's entries in the order the file writes them (toml11 keeps them in a hash map).
std::vector<std::pair<std::string, const toml::value*>> in_file_order(const toml::value& table) {
  std::vector<std::pair<std::string, const toml::value*>> entries;
  for (const auto& [key, value] : table.as_table()) entries.emplace_back(key, &value);
  std::stable_sort(entries.begin(), entries.end(),
                   [](const auto& a, const auto& b) { return line_of(*a.second) < line_of(*b.second); });
  return entries;
}

class StudyReader {
 public:
  explicit StudyReader(fs::path file) : file_(std::move(file)) {}

  StudyConfig read() {
    const toml::value root = read_toml_file(file_);
    check_keys(root, "", {"study", "group"});
    StudyConfig study;
    study.file = file_;
    const toml::value& head = table(root, "study");
    check_keys(head, "study", {"name", "description", "site"});
    study.name = name(head, "study.name");
    if (head.contains("description")) study.description = text(head.at("description"), "study.description");
    const std::string site = text(required(head, "site", "study.site"), "study.site");
    study.site = file_.parent_path() / site;
    if (!root.contains("group") || !root.at("group").is_array() || root.at("group").as_array().empty()) {
      throw ConfigError(file_, root.contains("group") ? line_of(root.at("group")) : 0, "group",
                        "a study needs at least one [[group]] of cases (with name = \"...\" and its zip or cross "
                        "table of keys to vary)");
    }
    std::set<std::string> group_names;
    for (const toml::value& group : root.at("group").as_array()) {
      if (!group.is_table()) throw ConfigError(file_, line_of(group), "group", "each group is a [[group]] table");
      read_group(group, group_names, study.cases);
    }
    return study;
  }

 private:
  fs::path file_;

  [[noreturn]] void fail(const toml::value& at, const std::string& key, const std::string& message) const {
    throw ConfigError(file_, line_of(at), key, message);
  }

  void check_keys(const toml::value& table, const std::string& prefix, const std::vector<std::string>& allowed) const {
    for (const auto& [key, value] : in_file_order(table)) {
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      const std::string path = prefix.empty() ? key : prefix + "." + key;
      std::string message = "unknown key in a study file; allowed here: ";
      for (std::size_t k = 0; k < allowed.size(); ++k) message += (k ? ", " : "") + allowed[k];
      const auto matches = schema::closest_matches(key, allowed, 1);
      if (!matches.empty()) message += "; did you mean '" + matches[0] + "'?";
      throw ConfigError(file_, line_of(*value), schema::excerpt(path), message);
    }
  }

  const toml::value& required(const toml::value& table, const std::string& key, const std::string& path) const {
    if (!table.contains(key)) fail(table, path, "is missing");
    return table.at(key);
  }

  const toml::value& table(const toml::value& root, const std::string& key) const {
    if (!root.contains(key)) throw ConfigError(file_, 0, key, "is missing: a study file starts with a [" + key + "] table");
    const toml::value& value = root.at(key);
    if (!value.is_table()) fail(value, key, "must be a table [" + key + "]");
    return value;
  }

  std::string text(const toml::value& value, const std::string& path) const {
    if (!value.is_string()) fail(value, path, "must be text in double quotes");
    return value.as_string().str;
  }

  // Names become folder names: letters, digits, '.', '_' and '-' only.
  std::string name(const toml::value& table, const std::string& path) const {
    const std::string key = path.substr(path.rfind('.') + 1);
    const toml::value& value = required(table, key, path);
    const std::string word = text(value, path);
    static const std::regex allowed(R"([A-Za-z0-9._-]{1,64})");
    if (!std::regex_match(word, allowed) || word == "." || word == "..") {
      fail(value, path, "\"" + schema::excerpt(word) + "\" is not allowed: 1-64 letters, digits, '.', '_' or '-' (it names a folder)");
    }
    return word;
  }

  // A value of a varied key, as --set takes it.
  std::string setting(const toml::value& value, const std::string& path) const {
    if (const auto text = scalar_text(value)) return *text;
    if (value.is_string()) return value.as_string().str;
    fail(value, path, "each value must be a number, true/false or text (not an array, table or date)");
  }

  // A zip or cross table: key -> its values, in file order.
  std::vector<std::pair<std::string, std::vector<std::string>>> varied(const toml::value& group,
                                                                        const std::string& table_key,
                                                                        const std::string& prefix) const {
    std::vector<std::pair<std::string, std::vector<std::string>>> keys;
    if (!group.contains(table_key)) return keys;
    const toml::value& table = group.at(table_key);
    const std::string path = prefix + "." + table_key;
    if (!table.is_table()) fail(table, path, "must be a table of site keys, each with a list of values");
    for (const auto& [key, values] : in_file_order(table)) {
      const std::string key_path = path + "." + key;
      if (!values->is_array() || values->as_array().empty()) {
        fail(*values, key_path, "must be a non-empty list of values, e.g. [0.0125, 0.00625]");
      }
      std::vector<std::string> settings;
      for (const toml::value& value : values->as_array()) settings.push_back(setting(value, key_path));
      keys.emplace_back(key, std::move(settings));
    }
    return keys;
  }

  std::vector<std::string> texts(const toml::value& group, const std::string& key, const std::string& path) const {
    std::vector<std::string> words;
    if (!group.contains(key)) return words;
    const toml::value& list = group.at(key);
    if (!list.is_array()) fail(list, path, "must be a list of text, e.g. [\"base.model=coulomb\"]");
    for (const toml::value& value : list.as_array()) words.push_back(text(value, path));
    return words;
  }

  void read_group(const toml::value& group, std::set<std::string>& group_names, std::vector<StudyCase>& cases) const {
    check_keys(group, "group", {"name", "description", "set", "labels", "zip", "cross"});
    const std::string group_name = name(group, "group.name");
    if (!group_names.insert(group_name).second) {
      fail(group.at("name"), "group.name", "\"" + group_name + "\" names two groups; each group needs its own name");
    }
    const std::string prefix = "group(" + group_name + ")";
    const std::vector<std::string> common = texts(group, "set", prefix + ".set");
    for (const std::string& override : common) {
      if (override.find('=') == std::string::npos) {
        fail(group.at("set"), prefix + ".set", "\"" + schema::excerpt(override) + "\" is not KEY=VALUE");
      }
    }
    const auto zip = varied(group, "zip", prefix);
    const auto cross = varied(group, "cross", prefix);
    // A key set in two places would be settled silently by the later (cross over zip over set).
    std::vector<std::pair<std::string, std::string>> places;  // key, the table that sets it
    const auto place = [&](const std::string& key, const std::string& where, const toml::value& at) {
      for (const auto& [earlier, earlier_where] : places) {
        if (earlier == key || earlier == other_spelling(key)) {
          const std::string other = earlier_where == where ? "it already sets" : prefix + "." + earlier_where + " sets";
          const std::string spelt = earlier == key ? "" : " (as '" + earlier + "', its other spelling)";
          fail(at, prefix + "." + where,
               "sets '" + key + "', which " + other + spelt + ": give each key of a group in one place");
        }
      }
      places.emplace_back(key, where);
    };
    for (const std::string& override : common) place(override_key(override), "set", group.at("set"));
    for (const auto& [key, values] : zip) place(key, "zip", group.at("zip"));
    for (const auto& [key, values] : cross) place(key, "cross", group.at("cross"));
    std::size_t n_zip = zip.empty() ? 1 : zip.front().second.size();
    for (const auto& [key, values] : zip) {
      if (values.size() != n_zip) {
        fail(group.at("zip"), prefix + ".zip." + key,
             "has " + std::to_string(values.size()) + " values where '" + zip.front().first + "' has " +
                 std::to_string(n_zip) + ": the lists of a zip table are read position by position and need equal lengths");
      }
    }
    // Each list has at least one value and at most most_cases (checked as the product grows), so
    // the product cannot wrap: 16 lists of 16 values are 2^64 cases, which is 0 in a size_t.
    std::size_t n_cross = 1;
    for (const auto& [key, values] : cross) {
      n_cross = values.size() > most_cases ? most_cases + 1 : n_cross * values.size();
      if (n_cross > most_cases) break;
    }
    if (n_zip > most_cases || n_cross > most_cases || n_zip * n_cross > most_cases ||
        cases.size() + n_zip * n_cross > most_cases) {
      fail(group, prefix, "expands to more than " + std::to_string(most_cases) + " cases in the study");
    }
    const std::vector<std::string> labels = texts(group, "labels", prefix + ".labels");
    if (!labels.empty() && labels.size() != n_zip) {
      fail(group.at("labels"), prefix + ".labels",
           "has " + std::to_string(labels.size()) + " labels for " + std::to_string(n_zip) +
               " positions of the zip table: give one label a position");
    }
    for (std::size_t z = 0; z < n_zip; ++z) {
      for (std::size_t c = 0; c < n_cross; ++c) {
        StudyCase study_case;
        study_case.group = group_name;
        study_case.overrides = common;
        for (const auto& [key, values] : zip) study_case.overrides.push_back(key + "=" + values[z]);
        std::size_t rest = c;
        std::vector<std::string> cross_settings;
        for (auto k = cross.rbegin(); k != cross.rend(); ++k) {  // the last key varies fastest
          cross_settings.insert(cross_settings.begin(), k->first + "=" + k->second[rest % k->second.size()]);
          rest /= k->second.size();
        }
        study_case.overrides.insert(study_case.overrides.end(), cross_settings.begin(), cross_settings.end());
        // Positions count from 1, not zero-padded: a case keeps its id when values are added to the
        // end of a list (padded to the count, a tenth value renamed g_1 ... g_9 to g_01 ... g_09,
        // and the study ran them all again).
        if (!labels.empty()) {
          study_case.label = labels[z];
          if (n_cross > 1) study_case.label += "_" + std::to_string(c + 1);
        } else {
          study_case.label = std::to_string(z * n_cross + c + 1);
        }
        study_case.id = group_name + "_" + study_case.label;
        static const std::regex allowed(R"([A-Za-z0-9._-]{1,140})");
        if (!std::regex_match(study_case.id, allowed)) {
          fail(group.at("labels"), prefix + ".labels",
               "\"" + schema::excerpt(study_case.label) + "\" is not allowed: letters, digits, '.', '_' or '-' (it names a folder)");
        }
        for (const StudyCase& earlier : cases) {
          if (earlier.id == study_case.id) {
            fail(group, prefix, "makes a second case named \"" + study_case.id + "\"; give the groups distinct labels");
          }
          // A case's id names its folder, and macOS's and Windows' file systems ignore letter case:
          // the two cases would write into one folder there.
          if (same_ignoring_case(earlier.id, study_case.id)) {
            fail(group, prefix, "makes a case named \"" + study_case.id + "\", which differs from the case \"" + earlier.id +
                                    "\" only in letter case (on a file system that ignores case they would share a folder); "
                                    "give the cases labels that differ in more than case");
          }
        }
        cases.push_back(std::move(study_case));
      }
    }
  }
};

}  // namespace

StudyConfig load_study(const fs::path& file) {
  if (!fs::is_regular_file(file)) {
    throw ConfigError(file, 0, "", fs::exists(file) ? "is not a file (give a study .toml file)" : "does not exist");
  }
  return StudyReader(file).read();
}

}  // namespace runout::config
