#include "basso/cli/http_client.h"

#include <gtest/gtest.h>

namespace basso::cli {
namespace {

TEST(ServerUrl, ParsesHostPortAndRefusesTheRest) {
  auto a = parse_server_url("http://127.0.0.1:8080");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->host, "127.0.0.1");
  EXPECT_EQ(a->port, 8080);
  auto b = parse_server_url("http://[::1]:9000/api");
  ASSERT_TRUE(b);
  EXPECT_EQ(b->host, "::1");
  EXPECT_EQ(b->port, 9000);
  auto c = parse_server_url("http://workshop-pi");
  ASSERT_TRUE(c);
  EXPECT_EQ(c->port, 80);
  for (const char* bad : {"https://x:1", "127.0.0.1:8080", "http://:80", "http://a:99999",
                          "http://a:8o", "http://a b"})
    EXPECT_FALSE(parse_server_url(bad)) << bad;
}

TEST(MultipartForm, BuildsABodyWithItsBoundary) {
  auto [body, type] = multipart_form(
      {{"spec", "{}", "", "application/json"}, {"file", "G0", "a.nc", "text/x-gcode"}});
  const std::string boundary = type.substr(type.find("boundary=") + 9);
  EXPECT_EQ(body.rfind("--" + boundary + "\r\n", 0), 0u);
  EXPECT_NE(body.find("filename=\"a.nc\""), std::string::npos);
  EXPECT_NE(body.find("--" + boundary + "--\r\n"), std::string::npos);
}

}  // namespace
}  // namespace basso::cli
