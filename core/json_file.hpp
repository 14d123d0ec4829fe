// One strict JSON loader for every file usvbench reads (scenarios, sweeps,
// fragments, future tune files) and for --set values. Beyond what nlohmann
// checks (syntax, UTF-8), it rejects with an InputError that names the file
// and, where known, the key or line/column:
//   - nesting deeper than kMaxJsonDepth levels (checked before parsing, so a
//     file of 100 000 brackets is refused at once instead of overflowing the
//     stack later);
//   - duplicate keys in one object (nlohmann would silently keep the last);
//   - numbers beyond the range of a double (1e309);
//   - files larger than kMaxJsonFileBytes (also bounds reads from pipes and
//     devices such as /dev/zero).
#pragma once

#include <cstddef>
#include <string>

#include "core/params.hpp"

namespace usv {

constexpr int kMaxJsonDepth = 64;
constexpr std::size_t kMaxJsonFileBytes = std::size_t(64) << 20;  // 64 MiB

// Malformed JSON (a syntax error). Strictness violations (depth, duplicate
// keys, out-of-range numbers) are plain InputErrors: --set tells the two apart
// (a syntax error there means "take the text as a bare string").
class JsonSyntaxError : public InputError {
 public:
  using InputError::InputError;
};

// Parses `text` strictly; `origin` names the source in messages (a file name,
// "--set controller.k1").
json parse_json_strict(const std::string& text, const std::string& origin);

// Reads and strictly parses a file; a missing or unreadable file is an InputError.
json load_json_file(const std::string& path);

// An InputError "<what>: <path> is not a folder (a FIFO, a regular file or a
// special file)" when `path` exists and is no folder; nothing when it is a
// folder or does not exist (the caller names a missing one).
void refuse_non_folder(const std::string& path, const std::string& what);

// A scenario (or fragment) given inline as an object, or as a path to a JSON
// file, relative paths taken from base_dir (the folder of the file that names
// it); anything else is an InputError naming `what`.
json load_maybe_path(const json& j, const std::string& base_dir, const std::string& what);

// True if `s` is valid UTF-8 (no overlongs, no surrogates, <= U+10FFFF).
bool valid_utf8(const std::string& s);

}  // namespace usv
