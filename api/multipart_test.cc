#include "api/multipart.h"

#include <gtest/gtest.h>

#include <string>

#include "common/errors.h"

namespace cleanmap::api {
namespace {

constexpr char kBoundary[] = "----cleanmapBoundary7MA4YWxk";

std::string Part(const std::string& name, const std::string& content,
                 const std::string& extra_headers = "") {
  return std::string("--") + kBoundary + "\r\nContent-Disposition: form-data; name=\"" + name +
         "\"\r\n" + extra_headers + "\r\n" + content + "\r\n";
}
std::string Close() { return std::string("--") + kBoundary + "--\r\n"; }

std::string ErrorOf(const std::string& body, MultipartLimits limits = {}) {
  try {
    ParseMultipartFormData(body, kBoundary, limits);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "(parsed)";
}

TEST(MultipartTest, BoundaryFromTheContentType) {
  EXPECT_EQ(MultipartBoundary("multipart/form-data; boundary=abc123"), "abc123");
  EXPECT_EQ(MultipartBoundary("Multipart/Form-Data; charset=utf-8; BOUNDARY=\"a b;c\""), "a b;c");
  EXPECT_FALSE(MultipartBoundary("application/json"));
  EXPECT_FALSE(MultipartBoundary("multipart/form-data"));
  EXPECT_FALSE(MultipartBoundary("multipart/form-data; boundary="));
  EXPECT_FALSE(MultipartBoundary("multipart/form-data; boundary=" + std::string(71, 'x')));
  EXPECT_FALSE(MultipartBoundary("multipart/mixed; boundary=abc"));
  EXPECT_TRUE(IsMultipartFormData("Multipart/Form-Data ; boundary=x"));
  EXPECT_FALSE(IsMultipartFormData("multipart/form-datax"));
}

TEST(MultipartTest, SplitsPartsWithBinaryContentIntact) {
  // Binary content with CR, LF, NUL and a near-boundary ("--" + most of it) inside.
  std::string png("\x89PNG\r\n\x1a\n\0\0\r\n--", 14);
  png += std::string(kBoundary).substr(0, 10) + "\r\n\r\n";
  const std::string body = "preamble to ignore\r\n" +
                           Part("color", png, "Content-Type: image/png\r\n") +
                           Part("metadata", "{\"t\":1}") + Close() + "epilogue";
  const auto parts = ParseMultipartFormData(body, kBoundary);
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(parts.at("color").content, png);
  EXPECT_EQ(parts.at("color").content_type, "image/png");
  EXPECT_EQ(parts.at("metadata").content, "{\"t\":1}");
}

TEST(MultipartTest, FilenamesQuotedNamesPaddingAndEmptyParts) {
  // Browsers and curl send a backslash as it is; only \\ and \" are escapes.
  const std::string body = "\r\n--" + std::string(kBoundary) +
                           " \t\r\ncontent-disposition: form-data; name=\"a;b\"; "
                           "filename=\"C:\\robot\\frame.png\"\r\n\r\n\r\n" +
                           "--" + kBoundary +
                           "\r\nContent-Disposition: form-data; name=\"q\\\"x\"; "
                           "filename=\"C:\\\\d\\f.png\"\r\n\r\nv\r\n" +
                           Part("empty", "") + Close();
  const auto parts = ParseMultipartFormData(body, kBoundary);
  ASSERT_EQ(parts.size(), 3u);
  EXPECT_EQ(parts.at("a;b").filename, "C:\\robot\\frame.png");
  EXPECT_EQ(parts.at("a;b").content, "");
  EXPECT_EQ(parts.at("q\"x").filename, "C:\\d\\f.png");
  EXPECT_EQ(parts.at("q\"x").content, "v");
  EXPECT_EQ(parts.at("empty").content, "");
}

TEST(MultipartTest, MalformedBodiesSayWhatIsWrong) {
  EXPECT_NE(ErrorOf("no boundary here").find("does not contain its boundary"), std::string::npos);
  const std::string truncated = Part("color", "abc").substr(0, 60);
  EXPECT_NE(ErrorOf(Part("color", "abcdef")).find("'color' is cut short"), std::string::npos)
      << ErrorOf(Part("color", "abcdef"));
  EXPECT_NE(ErrorOf(truncated).find("ends before its closing boundary"), std::string::npos)
      << ErrorOf(truncated);
  // Cut right after a boundary, or after its line.
  for (const std::string& cut :
       {std::string("--") + kBoundary, std::string("--") + kBoundary + "\r\n",
        Part("a", "1") + "--" + kBoundary}) {
    EXPECT_NE(ErrorOf(cut).find("ends before its closing boundary"), std::string::npos)
        << ErrorOf(cut);
  }
  // A part without the empty line after its headers does not swallow the next part.
  const std::string no_blank = std::string("--") + kBoundary +
                               "\r\nContent-Disposition: form-data; name=\"a\"\r\n" +
                               Part("b", "2") + Close();
  EXPECT_NE(ErrorOf(no_blank).find("no empty line after its headers"), std::string::npos)
      << ErrorOf(no_blank);
  EXPECT_NE(ErrorOf(Part("a", "1") + Part("a", "2") + Close()).find("'a' is sent twice"),
            std::string::npos);
  const std::string no_name =
      std::string("--") + kBoundary + "\r\nContent-Disposition: form-data\r\n\r\nx\r\n" + Close();
  EXPECT_NE(ErrorOf(no_name).find("no Content-Disposition: form-data; name"), std::string::npos);
  const std::string not_form = std::string("--") + kBoundary +
                               "\r\nContent-Disposition: attachment; name=\"a\"\r\n\r\nx\r\n" +
                               Close();
  EXPECT_NE(ErrorOf(not_form).find("must be form-data"), std::string::npos);
  const std::string bad_line = std::string("--") + kBoundary + "junk\r\n" + Close();
  EXPECT_NE(ErrorOf(bad_line).find("must end with CRLF"), std::string::npos) << ErrorOf(bad_line);
  std::string many;
  for (int k = 0; k < 5; ++k) many += Part("p" + std::to_string(k), "x");
  EXPECT_NE(ErrorOf(many + Close(), {4, 8192}).find("more than 4 parts"), std::string::npos);
  EXPECT_EQ(ErrorOf(many + Close(), {5, 8192}), "(parsed)");
  const std::string long_header = Part("a", "x", "X-Pad: " + std::string(200, 'y') + "\r\n");
  EXPECT_NE(ErrorOf(long_header + Close(), {32, 100}).find("headers do not end within 100"),
            std::string::npos);
}

}  // namespace
}  // namespace cleanmap::api
