#include "core/json_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace usv {

namespace {

// 1-based line and column of byte offset `pos` in `text`.
std::string line_col(const std::string& text, std::size_t pos) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < pos && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(col);
}

// Depth of brackets outside strings; throws at the first bracket beyond the limit.
void check_depth(const std::string& text, const std::string& origin) {
  int depth = 0;
  bool in_string = false, escape = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escape) escape = false;
      else if (c == '\\') escape = true;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth)
        throw InputError(origin + ": " + line_col(text, i) + ": nesting deeper than " +
                         std::to_string(kMaxJsonDepth) + " levels");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

// Builds the DOM like nlohmann's own SAX DOM parser, but knows the path of
// every value: duplicate keys and out-of-range numbers are reported by key.
class StrictSax {
 public:
  using number_integer_t = json::number_integer_t;
  using number_unsigned_t = json::number_unsigned_t;
  using number_float_t = json::number_float_t;
  using string_t = json::string_t;
  using binary_t = json::binary_t;

  StrictSax(const std::string& text, const std::string& origin) : text_(text), origin_(origin) {}

  bool null() { return add(json(nullptr)); }
  bool boolean(bool v) { return add(json(v)); }
  bool number_integer(number_integer_t v) { return add(json(v)); }
  bool number_unsigned(number_unsigned_t v) { return add(json(v)); }
  bool number_float(number_float_t v, const string_t&) { return add(json(v)); }
  bool string(string_t& v) { return add(json(std::move(v))); }
  bool binary(binary_t& v) { return add(json::binary(std::move(v))); }

  bool start_object(std::size_t) { return open(json::object()); }
  bool start_array(std::size_t) { return open(json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(string_t& k) {
    Frame& f = frames_.back();
    if (!f.keys.insert(k).second)
      throw InputError(origin_ + ": " + where(k) + ": duplicate key (JSON objects must not repeat a key)");
    key_ = k;
    return true;
  }

  bool parse_error(std::size_t position, const std::string& last_token, const nlohmann::detail::exception& ex) {
    if (ex.id == 406) {  // out_of_range: number overflow
      const std::string at = where(pending_key());
      throw InputError(origin_ + ": " + (at == "(top level)" ? std::string() : at + ": ") + "number " + last_token +
                       " is beyond the range of a double (" + line_col(text_, position > 0 ? position - 1 : 0) +
                       ")");
    }
    throw JsonSyntaxError(origin_ + ": malformed JSON: " + ex.what());
  }

  json result() { return std::move(root_); }

 private:
  struct Frame {
    json* node;
    std::string name;  // this container's key (or index) in its parent
    std::set<std::string> keys;
  };

  std::string pending_key() const {
    if (frames_.empty()) return "";
    const Frame& f = frames_.back();
    return f.node->is_array() ? std::to_string(f.node->size()) : key_;
  }

  // Dotted path of `leaf` inside the current container.
  std::string where(const std::string& leaf) const {
    std::string p;
    for (std::size_t i = 1; i < frames_.size(); ++i) p = join_path(p, frames_[i].name);
    p = join_path(p, leaf);
    return p.empty() ? "(top level)" : p;
  }

  json* place(json&& v, std::string& name) {
    if (frames_.empty()) {
      root_ = std::move(v);
      name.clear();
      return &root_;
    }
    json& parent = *frames_.back().node;
    if (parent.is_array()) {
      name = std::to_string(parent.size());
      parent.push_back(std::move(v));
      return &parent.back();
    }
    name = key_;
    json& slot = parent[key_];
    slot = std::move(v);
    return &slot;
  }

  bool add(json&& v) {
    std::string name;
    place(std::move(v), name);
    return true;
  }

  bool open(json&& container) {
    if (static_cast<int>(frames_.size()) >= kMaxJsonDepth)
      throw InputError(origin_ + ": " + where(pending_key()) + ": nesting deeper than " +
                       std::to_string(kMaxJsonDepth) + " levels");
    std::string name;
    json* node = place(std::move(container), name);
    frames_.push_back(Frame{node, name, {}});
    return true;
  }

  bool close() {
    frames_.pop_back();
    return true;
  }

  const std::string& text_;
  const std::string& origin_;
  json root_;
  std::vector<Frame> frames_;
  std::string key_;
};

}  // namespace

bool valid_utf8(const std::string& s) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const std::size_t n = s.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned c = p[i];
    if (c < 0x80) {
      ++i;
      continue;
    }
    int len = 0;
    unsigned cp = 0, min = 0;
    if (c >= 0xC2 && c <= 0xDF) len = 2, cp = c & 0x1F, min = 0x80;
    else if (c >= 0xE0 && c <= 0xEF) len = 3, cp = c & 0x0F, min = 0x800;
    else if (c >= 0xF0 && c <= 0xF4) len = 4, cp = c & 0x07, min = 0x10000;
    else return false;
    if (i + len > n) return false;
    for (int k = 1; k < len; ++k) {
      if ((p[i + k] & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (p[i + k] & 0x3F);
    }
    if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += len;
  }
  return true;
}

json parse_json_strict(const std::string& text, const std::string& origin) {
  check_depth(text, origin);
  StrictSax sax(text, origin);
  try {
    json::sax_parse(text, &sax);
  } catch (const InputError&) {
    throw;
  } catch (const json::exception& e) {  // defensive: every nlohmann error is bad input here
    throw InputError(origin + ": malformed JSON: " + e.what());
  }
  return sax.result();
}

void refuse_non_folder(const std::string& path, const std::string& what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || S_ISDIR(st.st_mode)) return;
  const char* kind = S_ISFIFO(st.st_mode) ? "a FIFO" : S_ISREG(st.st_mode) ? "a regular file" : "a special file";
  throw InputError(what + ": " + path + " is not a folder (" + kind + ")");
}

json load_json_file(const std::string& path) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; anything but a regular
  // file (FIFO, folder, device) is refused before a byte is read.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw InputError(path + ": cannot open this JSON file (" + std::strerror(errno) + ")");
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    const bool fifo = S_ISFIFO(st.st_mode), dir = S_ISDIR(st.st_mode);
    ::close(fd);
    throw InputError(path + ": not a regular file (" + (fifo ? "a FIFO" : dir ? "a folder" : "a special file") +
                     "); give a JSON file");
  }
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  std::FILE* f = ::fdopen(fd, "rb");
  if (!f) {
    const int err = errno;
    ::close(fd);
    throw InputError(path + ": cannot open this JSON file (" + std::strerror(err) + ")");
  }
  std::string text;
  char buf[65536];
  for (;;) {
    const std::size_t n = std::fread(buf, 1, sizeof buf, f);
    text.append(buf, n);
    if (text.size() > kMaxJsonFileBytes) {
      std::fclose(f);
      throw InputError(path + ": larger than " + std::to_string(kMaxJsonFileBytes >> 20) +
                       " MiB; not a scenario or sweep file");
    }
    if (n < sizeof buf) break;
  }
  const bool failed = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (failed) throw InputError(path + ": cannot read (" + std::strerror(err) + ")");
  return parse_json_strict(text, path);
}

json load_maybe_path(const json& j, const std::string& base_dir, const std::string& what) {
  if (j.is_string()) {
    std::filesystem::path p(j.get<std::string>());
    if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
    return load_json_file(p.string());
  }
  if (!j.is_object()) throw InputError(what + ": must be a scenario object or a path to one");
  return j;
}

}  // namespace usv
