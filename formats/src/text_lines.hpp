// Line and token scanning shared by the text readers (OBJ, OFF, ASCII PLY and STL), so every
// error can name the line it stopped at.
#pragma once

#include <delone_formats/error.hpp>

#include <charconv>
#include <cmath>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>

namespace delone {

inline std::string read_whole_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(DELONE_ERROR_NOT_FOUND, "cannot open '" + path + "'");
  in.seekg(0, std::ios::end);
  const auto size = in.tellg();
  if (size < 0) fail(DELONE_ERROR_IO, "cannot read '" + path + "'");
  std::string bytes(static_cast<size_t>(size), '\0');
  in.seekg(0);
  in.read(bytes.data(), size);
  if (in.gcount() != size) fail(DELONE_ERROR_IO, "cannot read '" + path + "'");
  return bytes;
}

// Text as the readers parse it: a UTF-8 byte-order mark dropped, UTF-16 (with its mark) narrowed
// to its ASCII characters (the formats' syntax is ASCII; other characters only occur in names).
inline std::string as_ascii_text(std::string bytes) {
  if (bytes.size() >= 3 && bytes.compare(0, 3, "\xEF\xBB\xBF") == 0) return bytes.substr(3);
  const bool be = bytes.size() >= 2 && bytes[0] == '\xFE' && bytes[1] == '\xFF';
  const bool le = bytes.size() >= 2 && bytes[0] == '\xFF' && bytes[1] == '\xFE';
  if (!be && !le) return bytes;
  std::string out;
  out.reserve(bytes.size() / 2);
  for (size_t i = 2; i + 1 < bytes.size(); i += 2) {
    const unsigned char hi = static_cast<unsigned char>(bytes[i + (be ? 0 : 1)]);
    const unsigned char lo = static_cast<unsigned char>(bytes[i + (be ? 1 : 0)]);
    out.push_back(hi == 0 && lo < 0x80 ? static_cast<char>(lo) : '?');
  }
  return out;
}

// Walks `text` line by line; `comment` (0: none) starts a comment running to the line's end.
class TextLines {
public:
  TextLines(std::string_view text, char comment, size_t offset = 0)
      : text_(text), comment_(comment), pos_(offset) {}

  // The next line with a token, trimmed of its comment; false at the end of the text.
  bool next() {
    while (pos_ < text_.size()) {
      size_t end = text_.find('\n', pos_);
      if (end == std::string_view::npos) end = text_.size();
      line_ = text_.substr(pos_, end - pos_);
      pos_ = end + 1;
      ++number_;
      if (comment_) {
        const size_t c = line_.find(comment_);
        if (c != std::string_view::npos) line_ = line_.substr(0, c);
      }
      cursor_ = 0;
      if (peek()) return true;
    }
    return false;
  }
  size_t number() const { return number_; }
  // Byte offset just past the current line.
  size_t offset() const { return pos_; }
  std::string_view line() const { return line_; }

  // The next whitespace-separated token of the current line ("" when none is left).
  std::string_view token() {
    skip_space();
    const size_t start = cursor_;
    while (cursor_ < line_.size() && !is_space(line_[cursor_]))
      ++cursor_;
    return line_.substr(start, cursor_ - start);
  }
  bool peek() {
    skip_space();
    return cursor_ < line_.size();
  }
  // The rest of the line, trimmed.
  std::string_view rest() {
    skip_space();
    std::string_view r = line_.substr(cursor_);
    while (!r.empty() && is_space(r.back()))
      r.remove_suffix(1);
    cursor_ = line_.size();
    return r;
  }

private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }
  void skip_space() {
    while (cursor_ < line_.size() && is_space(line_[cursor_]))
      ++cursor_;
  }
  std::string_view text_;
  char comment_;
  size_t pos_;
  std::string_view line_;
  size_t cursor_ = 0;
  size_t number_ = 0;
};

inline bool parse_number(std::string_view token, double& out) {
  if (token.empty()) return false;
  if (token.front() == '+') token.remove_prefix(1);
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), out);
  return ec == std::errc() && end == token.data() + token.size();
}

// Why `token` did not parse as a number, for the reader's message.
inline std::string not_a_number(std::string_view token) {
  double v = 0;
  std::string_view t = token;
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec == std::errc::result_out_of_range && end == t.data() + t.size())
    return "'" + std::string(token) + "' is beyond the range of a double";
  return "'" + std::string(token) + "' is not a number";
}

// A number for a message: shortest round-trip text, whatever its size (no cast to an integer).
inline std::string number_text(double value) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return ec == std::errc() ? std::string(buffer, end) : std::string("?");
}

inline bool parse_integer(std::string_view token, long long& out) {
  if (token.empty()) return false;
  if (token.front() == '+') token.remove_prefix(1);
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), out);
  return ec == std::errc() && end == token.data() + token.size();
}

} // namespace delone
