#include <gtest/gtest.h>

#include "multipart.hpp"

using adit::server::multipart_boundary;
using adit::server::MultipartError;
using adit::server::parse_multipart;

namespace {

std::string body_of(const std::string& b, const std::string& parts_text) {
  return parts_text + "--" + b + "--\r\n";
}

std::string part(const std::string& b, const std::string& headers, const std::string& data) {
  return "--" + b + "\r\n" + headers + "\r\n\r\n" + data + "\r\n";
}

}  // namespace

TEST(Multipart, BoundaryFromContentType) {
  EXPECT_EQ(multipart_boundary("multipart/form-data; boundary=abc123"), "abc123");
  EXPECT_EQ(multipart_boundary("Multipart/Form-Data;boundary=\"a b:c\""), "a b:c");
  EXPECT_EQ(multipart_boundary("multipart/form-data; charset=utf-8; boundary=x"), "x");
  EXPECT_THROW(multipart_boundary("multipart/form-data"), MultipartError);
  EXPECT_THROW(multipart_boundary("multipart/form-data; boundary="), MultipartError);
  EXPECT_THROW(multipart_boundary("multipart/mixed; boundary=x"), MultipartError);
  EXPECT_THROW(multipart_boundary("multipart/form-data; boundary=\"unterminated"), MultipartError);
  EXPECT_THROW(multipart_boundary("multipart/form-data; boundary=" + std::string(71, 'a')),
               MultipartError);
  EXPECT_THROW(multipart_boundary("multipart/form-data; boundary=a{b"), MultipartError);
}

TEST(Multipart, SplitsPartsWithBinaryDataAndNames) {
  const std::string b = "XyZ";
  std::string binary("a\0b\r\nc--XyZ-not-a-delimiter\r\n", 30);
  const std::string body =
      body_of(b, part(b,
                      "Content-Disposition: form-data; name=\"scan\"; filename=\"s.ply\"\r\n"
                      "Content-Type: application/octet-stream",
                      binary) +
                     part(b, "content-disposition: form-data; name=options", "{\"seed\": 3}"));
  const auto parts = parse_multipart(body, b);
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(parts[0].name, "scan");
  EXPECT_EQ(parts[0].filename, "s.ply");
  EXPECT_EQ(parts[0].content_type, "application/octet-stream");
  EXPECT_EQ(std::string(parts[0].data), binary);
  EXPECT_EQ(parts[1].name, "options");
  EXPECT_EQ(parts[1].data, "{\"seed\": 3}");
  // The parts are views into the body, not copies.
  EXPECT_GE(parts[0].data.data(), body.data());
  EXPECT_LT(parts[0].data.data(), body.data() + body.size());
}

TEST(Multipart, EmptyPartAndPreamble) {
  const std::string b = "bb";
  const std::string body =
      "preamble text\r\n" +
      body_of(b, part(b, "Content-Disposition: form-data; name=\"trajectory\"", ""));
  const auto parts = parse_multipart(body, b);
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_EQ(parts[0].name, "trajectory");
  EXPECT_TRUE(parts[0].data.empty());
}

TEST(Multipart, RefusesMalformedBodies) {
  const std::string b = "bnd";
  const std::string good = part(b, "Content-Disposition: form-data; name=\"scan\"", "1 2 3");
  // No closing delimiter (truncated upload).
  EXPECT_THROW(parse_multipart(good, b), MultipartError);
  // Truncated inside a part.
  EXPECT_THROW(
      parse_multipart("--bnd\r\nContent-Disposition: form-data; name=\"scan\"\r\n\r\n12", b),
      MultipartError);
  // Boundary missing entirely.
  EXPECT_THROW(parse_multipart("just some bytes", b), MultipartError);
  // No Content-Disposition, not form-data, no name, malformed header line.
  EXPECT_THROW(parse_multipart(body_of(b, part(b, "Content-Type: text/plain", "x")), b),
               MultipartError);
  EXPECT_THROW(
      parse_multipart(body_of(b, part(b, "Content-Disposition: attachment; name=a", "x")), b),
      MultipartError);
  EXPECT_THROW(parse_multipart(body_of(b, part(b, "Content-Disposition: form-data", "x")), b),
               MultipartError);
  EXPECT_THROW(parse_multipart(body_of(b, part(b, "garbage line", "x")), b), MultipartError);
  // Headers that never end.
  EXPECT_THROW(parse_multipart("--bnd\r\nContent-Disposition: form-data; name=a\r\n", b),
               MultipartError);
  // Delimiter followed by junk instead of CRLF or "--".
  EXPECT_THROW(parse_multipart("--bndjunk\r\n", b), MultipartError);
  // No parts at all.
  EXPECT_THROW(parse_multipart("--bnd--\r\n", b), MultipartError);
}

TEST(Multipart, EnforcesLimits) {
  const std::string b = "q";
  std::string many;
  for (int i = 0; i < 5; ++i) {
    many += part(b, "Content-Disposition: form-data; name=\"p" + std::to_string(i) + "\"", "v");
  }
  adit::server::MultipartLimits limits;
  limits.max_parts = 4;
  EXPECT_THROW(parse_multipart(body_of(b, many), b, limits), MultipartError);
  limits.max_parts = 5;
  EXPECT_EQ(parse_multipart(body_of(b, many), b, limits).size(), 5u);
  limits.max_header_bytes = 10;
  EXPECT_THROW(parse_multipart(body_of(b, many), b, limits), MultipartError);
}
