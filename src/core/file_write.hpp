// Nothing half-written, nothing lost: a file is written under a unique temporary name beside
// its target (mkstemp in the target's folder, keeping the extension for writers that pick a
// format by it), checked, flushed to the disk (fsync), and renamed into place only then; on
// any failure, and on SIGINT / SIGTERM / SIGHUP while it is being written, the temporary is
// removed and the target is left as it was. A target that is a symbolic link is written
// through it (the link stays); one that is not a regular file (a pipe, /dev/stdout) is
// written directly; "-" means standard output.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace volray {

// `write` writes the file at the path it is given and throws Error when it cannot;
// `verify`, if given, reads the temporary back and throws when it is not whole.
void writeThroughTemporary(const std::string& path,
                           const std::function<void(const std::string& temporary)>& write,
                           const std::function<void(const std::string& temporary)>& verify = {});

// What runs once a file is whole and before it is renamed into place: a command's other
// outputs, written there, take their places only if this one will.
using Alongside = std::function<void()>;

// `text` to `path` through writeThroughTemporary, every write, flush and close checked.
void writeTextFile(const std::string& path, const std::string& text,
                   const Alongside& alongside = {});

// Several outputs of one command as one write: each writer writes its file and calls the
// Alongside it is given before its rename, so every file is renamed only after the later
// ones are; a failure of any leaves every target as it was (only a rename failing after
// the later renames could split them).
using Writer = std::function<void(const Alongside& alongside)>;
void writeAll(const std::vector<Writer>& writers);

// Throws when two of a command's outputs are one file (the second would replace the
// first); "" and "-" are skipped.
void refuseRepeatedOutputs(const std::vector<std::string>& outputs);

// Throws unless `path` is a regular file (after links): opening a pipe or a device to read
// would wait for a writer that may never come.
void requireRegularFile(const std::string& path, const std::string& what);

// Throws when `output` names the same file as `input` (an output must not replace an input).
void refuseOutputOverInput(const std::string& output, const std::string& input);

}  // namespace volray
