// The settings a command line, a bench sweep or a batch override may change, one row
// each: its name (the flag is --name, the sweep key is name), the scene field it sets and
// how its text becomes a JSON value. Values are not checked here beyond their syntax:
// they are written into the scene's JSON and checked by Scene::parse, the one place every
// field is validated, so a flag and a scene field obey the same rule and the same message.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/json_fields.hpp"

namespace volray {

struct SettingKey {
  enum class Kind {
    number,   // "0.25"
    integer,  // "256"
    boolean,  // true|false (a flag without a value on the command line)
    text,     // a name: the scene's parser checks it against the enum's table
    triple,   // "R,G,B"
    numbers,  // "a,b,c,...": an array; the scene's parser checks the count
    box,      // "x0,x1,y0,y1,z0,z1": an array of six (the crop box)
    plane,    // "ox,oy,oz,nx,ny,nz": an object {origin, normal}
    size,     // "WxH", or "N" for N x N: sets /render/width and /render/height
    step,     // "0.5" (mm) or "0.5v" (voxels of the smallest spacing)
  };
  const char* name;     // canonical: as a flag "--name", as a sweep key "name"
  const char* alias;    // an older flag spelling, or nullptr
  const char* pointer;  // the JSON pointer of the scene field it sets
  Kind kind;
  std::string help;  // names of an enum's values come from its table
  // A flag that may stand alone (--orientation-marker): the text it then means.
  const char* alone = nullptr;
};

// Every row, in the order --help lists them.
const std::vector<SettingKey>& settingKeys();
// By name or alias; '_' and '-' are the same ("preint_size" = "preint-size"). nullptr if none.
const SettingKey* findSettingKey(std::string_view name);
// "step, size, ..." for error messages.
std::string settingKeyNames();

// JSON values to be written at pointers of a scene's JSON, remembering who set each.
class ScenePatch {
 public:
  // Converts `text` by the key's kind; a syntax error names `origin` ("--step").
  void set(const SettingKey& key, std::string_view text, const std::string& origin);
  // "KEY=VALUE" with KEY any setting's name: what batch overrides and tests use.
  void set(std::string_view assignment, const std::string& origin);
  // Adds `other`'s values after this one's (they win where both set a field).
  void append(const ScenePatch& other);
  // Writes the values. A flag that adds a volume (--labels, --overlay) turns a one-volume
  // scene into the volumes form first; then a TF flag sets the first volume's.
  void applyTo(Json& scene) const;
  // Who set each field, by the pointers the last applyTo wrote (before any: as given).
  const FieldOrigins& origins() const { return applied_.empty() ? origins_ : applied_; }
  bool empty() const { return values_.empty(); }

 private:
  std::vector<std::pair<Json::json_pointer, Json>> values_;
  FieldOrigins origins_;
  mutable FieldOrigins applied_;  // origins_ under the pointers applyTo resolved them to
};

}  // namespace volray
