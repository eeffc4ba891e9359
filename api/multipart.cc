#include "api/multipart.h"

#include <algorithm>
#include <cctype>
#include <vector>

#include "common/errors.h"

namespace cleanmap::api {
namespace {

constexpr std::string_view kCrlf = "\r\n";

std::string Lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// `type; key=value; key="quoted \" value"`: the type (lower case) and the parameters (keys in
// lower case). Semicolons inside quotes do not split.
struct HeaderValue {
  std::string type;
  std::map<std::string, std::string> params;
};

// In a quoted string only \" and \\ are taken as escapes: browsers and curl percent-encode
// quotes and send a backslash as it is (a Windows path in a filename).
bool IsEscape(std::string_view s, size_t k) {
  return s[k] == '\\' && k + 1 < s.size() && (s[k + 1] == '"' || s[k + 1] == '\\');
}

HeaderValue ParseParameters(std::string_view value) {
  HeaderValue out;
  std::vector<std::string_view> pieces;
  bool quoted = false;
  size_t start = 0;
  for (size_t k = 0; k < value.size(); ++k) {
    if (quoted && IsEscape(value, k)) {
      ++k;
    } else if (value[k] == '"') {
      quoted = !quoted;
    } else if (value[k] == ';' && !quoted) {
      pieces.push_back(value.substr(start, k - start));
      start = k + 1;
    }
  }
  pieces.push_back(value.substr(std::min(start, value.size())));
  out.type = Lower(Trim(pieces[0]));
  for (size_t p = 1; p < pieces.size(); ++p) {
    const std::string_view piece = Trim(pieces[p]);
    const size_t eq = piece.find('=');
    if (eq == std::string_view::npos) continue;
    const std::string key = Lower(Trim(piece.substr(0, eq)));
    std::string_view raw = Trim(piece.substr(eq + 1));
    std::string text;
    if (raw.size() >= 2 && raw.front() == '"' && raw.back() == '"') {
      raw = raw.substr(1, raw.size() - 2);
      for (size_t k = 0; k < raw.size(); ++k) {
        if (IsEscape(raw, k)) ++k;
        text += raw[k];
      }
    } else {
      text = std::string(raw);
    }
    out.params.emplace(key, std::move(text));
  }
  return out;
}

// Where the empty line after a part's headers starts (`at`: the headers' first byte).
template <typename CutShort>
size_t EndOfHeaders(std::string_view body, size_t at, const std::string& delimiter,
                    const MultipartLimits& limits, const CutShort& cut_short) {
  const std::string_view window = body.substr(at, limits.max_header_bytes + 4);
  const size_t found = window.find("\r\n\r\n");
  const std::string too_long = "a multipart part's headers do not end within " +
                               std::to_string(limits.max_header_bytes) + " bytes";
  if (found == std::string_view::npos) {
    if (at + window.size() == body.size() && window.find(delimiter) == std::string_view::npos) {
      throw cut_short();
    }
    throw InvalidInput(window.find(delimiter) != std::string_view::npos
                           ? "a multipart part has no empty line after its headers"
                           : too_long);
  }
  const size_t next_boundary = window.find(delimiter);
  if (next_boundary != std::string_view::npos && next_boundary < found) {
    throw InvalidInput("a multipart part has no empty line after its headers");
  }
  if (found > limits.max_header_bytes) throw InvalidInput(too_long);
  return at + found;
}

// Content-Disposition (form-data, its name and filename) and Content-Type of one part; returns
// the field's name.
std::optional<std::string> ParsePartHeaders(std::string_view headers, FormPart* part) {
  std::optional<std::string> name;
  size_t line_start = 0;
  while (line_start < headers.size()) {
    size_t line_end = headers.find(kCrlf, line_start);
    if (line_end == std::string_view::npos) line_end = headers.size();
    const std::string_view line = headers.substr(line_start, line_end - line_start);
    line_start = line_end + kCrlf.size();
    const size_t colon = line.find(':');
    if (colon == std::string_view::npos) throw InvalidInput("a multipart part header has no ':'");
    const std::string header = Lower(Trim(line.substr(0, colon)));
    const std::string_view value = Trim(line.substr(colon + 1));
    if (header == "content-disposition") {
      const HeaderValue disposition = ParseParameters(value);
      if (disposition.type != "form-data") {
        throw InvalidInput("a multipart part's Content-Disposition must be form-data");
      }
      if (const auto n = disposition.params.find("name"); n != disposition.params.end()) {
        name = n->second;
      }
      if (const auto f = disposition.params.find("filename"); f != disposition.params.end()) {
        part->filename = f->second;
      }
    } else if (header == "content-type") {
      part->content_type = std::string(value);
    }
  }
  return name;
}

}  // namespace

bool IsMultipartFormData(std::string_view content_type) {
  return ParseParameters(content_type).type == "multipart/form-data";
}

std::optional<std::string> MultipartBoundary(std::string_view content_type) {
  const HeaderValue v = ParseParameters(content_type);
  if (v.type != "multipart/form-data") return std::nullopt;
  const auto it = v.params.find("boundary");
  if (it == v.params.end() || it->second.empty() || it->second.size() > 70) return std::nullopt;
  for (const char c : it->second) {
    if (c == '\r' || c == '\n' || static_cast<unsigned char>(c) < 0x20) return std::nullopt;
  }
  return it->second;
}

std::map<std::string, FormPart> ParseMultipartFormData(std::string_view body,
                                                       std::string_view boundary,
                                                       const MultipartLimits& limits) {
  const std::string dash = "--" + std::string(boundary);
  const std::string delimiter = std::string(kCrlf) + dash;  // before every boundary but the first
  size_t at = 0;
  if (body.substr(0, dash.size()) != dash) {
    const size_t found = body.find(delimiter);
    if (found == std::string_view::npos) {
      throw InvalidInput("the multipart body does not contain its boundary '" +
                         std::string(boundary) + "'");
    }
    at = found + kCrlf.size();  // a preamble before the first boundary is ignored
  }
  const auto cut_short = [&] {
    return InvalidInput("the multipart body ends before its closing boundary '--" +
                        std::string(boundary) + "--' (cut short?)");
  };
  std::map<std::string, FormPart> parts;
  while (true) {
    at += dash.size();
    if (body.substr(at, 2) == "--") return parts;  // the closing boundary; an epilogue is ignored
    while (at < body.size() && (body[at] == ' ' || body[at] == '\t')) ++at;
    if (at + kCrlf.size() > body.size()) throw cut_short();
    if (body.substr(at, 2) != kCrlf) {
      throw InvalidInput("a multipart boundary line must end with CRLF");
    }
    at += 2;
    if (parts.size() == limits.max_parts) {
      throw InvalidInput("the multipart body has more than " + std::to_string(limits.max_parts) +
                         " parts");
    }
    // The part's headers, up to an empty line that comes within the limit and before the next
    // boundary (else a part without one would swallow the next part's headers).
    const bool no_headers = body.substr(at, 2) == kCrlf;
    const size_t blank = no_headers ? at : EndOfHeaders(body, at, delimiter, limits, cut_short);
    FormPart part;
    const std::optional<std::string> name = ParsePartHeaders(body.substr(at, blank - at), &part);
    if (!name) {
      throw InvalidInput("a multipart part has no Content-Disposition: form-data; name=...");
    }
    // The content, up to CRLF and the next boundary.
    const size_t content_start = blank + (no_headers ? 1 : 2) * kCrlf.size();
    const size_t next = body.find(delimiter, content_start);
    if (next == std::string_view::npos) {
      throw InvalidInput("multipart field '" + *name + "' is cut short: the body ends before its " +
                         "closing boundary '--" + std::string(boundary) + "--'");
    }
    part.content = std::string(body.substr(content_start, next - content_start));
    if (!parts.emplace(*name, std::move(part)).second) {
      throw InvalidInput("multipart field '" + *name + "' is sent twice");
    }
    at = next + kCrlf.size();
  }
}

}  // namespace cleanmap::api
