// What volray reads off a file's name: its extension (the format it picks) and its stem
// (the name a batch job or a label's {name} gives a volume).
#pragma once

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>

namespace volray {

// ".png", ".nii" from "A.PNG", "b.nii": the last extension, lower case ("" for none).
inline std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

// "ct.nii.gz" -> "ct", "brain.vti" -> "brain": the file name without its extension, and
// one more under ".gz".
inline std::string volumeStem(const std::string& path) {
  std::filesystem::path name = std::filesystem::path(path).filename();
  if (name.extension() == ".gz") name = name.stem();
  return name.stem().string();
}

}  // namespace volray
