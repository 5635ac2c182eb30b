// A WebDriver client for browser tests: starts chromedriver (Debian's chromium-driver) on a free
// loopback port, opens one headless Chromium session, and speaks the W3C WebDriver protocol over
// HTTP/1.1, one connection per command, with JSON read by yaml-cpp. Failures throw
// std::runtime_error with the command and chromedriver's message. The destructor ends the session
// (Chromium exits) and then chromedriver. Thread safety: one thread per client.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "vantage/controller/plot_svg.hpp"

namespace vantage::testing {

inline constexpr const char* kChromium = "/usr/bin/chromium";
inline constexpr const char* kChromedriver = "/usr/bin/chromedriver";

inline std::string base64_decoded(const std::string& text) {
  std::string out;
  std::uint32_t acc = 0;
  int bits = 0;
  for (char c : text) {
    int v;
    if (c >= 'A' && c <= 'Z')
      v = c - 'A';
    else if (c >= 'a' && c <= 'z')
      v = c - 'a' + 26;
    else if (c >= '0' && c <= '9')
      v = c - '0' + 52;
    else if (c == '+')
      v = 62;
    else if (c == '/')
      v = 63;
    else
      continue;  // padding, line breaks
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((acc >> bits) & 0xff);
    }
  }
  return out;
}

class WebDriver {
 public:
  // Starts chromedriver and a headless Chromium with a window of width x height px. The flags
  // keep Chromium off the network (this machine has none) and give it SwiftShader's WebGL.
  WebDriver(const std::filesystem::path& log, int width_px, int height_px) {
    port_ = free_port();
    if (!driver_.start({kChromedriver, "--port=" + std::to_string(port_)}, log))
      throw std::runtime_error(std::string(kChromedriver) + ": cannot start (chromium-driver)");
    if (!eventually(
            [&] {
              try {
                return request("GET", "/status", "")["value"]["ready"].as<bool>();
              } catch (const std::exception&) {
                return false;
              }
            },
            30))
      throw std::runtime_error("chromedriver did not become ready: " +
                               driver_.log().substr(0, 2000));
    const std::string args =
        "[\"--headless\",\"--no-sandbox\",\"--disable-gpu\",\"--enable-unsafe-swiftshader\","
        "\"--disable-quic\",\"--no-first-run\",\"--disable-background-networking\","
        "\"--disable-component-update\",\"--disable-sync\",\"--allow-file-access-from-files\","
        "\"--window-size=" +
        std::to_string(width_px) + "," + std::to_string(height_px) + "\"]";
    const YAML::Node reply =
        request("POST", "/session",
                "{\"capabilities\":{\"alwaysMatch\":{\"goog:chromeOptions\":{\"binary\":" +
                    controller::json_quoted(kChromium) + ",\"args\":" + args +
                    "},\"goog:loggingPrefs\":{\"browser\":\"ALL\"}}}}");
    session_ = reply["value"]["sessionId"].as<std::string>();
  }
  WebDriver(const WebDriver&) = delete;
  WebDriver& operator=(const WebDriver&) = delete;
  ~WebDriver() {
    try {
      if (!session_.empty()) request("DELETE", "/session/" + session_, "");
    } catch (const std::exception&) {
    }
    driver_.signal(SIGTERM);
    driver_.wait(5.0);
  }

  void navigate(const std::string& url) {
    command("POST", "/url", "{\"url\":" + controller::json_quoted(url) + "}");
  }
  // Runs a script's body in the page (`return` gives the value) and returns its value.
  YAML::Node execute(const std::string& script) {
    return command("POST", "/execute/sync",
                   "{\"script\":" + controller::json_quoted(script) + ",\"args\":[]}");
  }
  std::string find(const std::string& css) {
    const YAML::Node e =
        command("POST", "/element",
                "{\"using\":\"css selector\",\"value\":" + controller::json_quoted(css) + "}");
    return e.begin()->second.as<std::string>();
  }
  void click(const std::string& element) {
    command("POST", "/element/" + element + "/click", "{}");
  }
  // The element as it is drawn now, as PNG bytes.
  std::string screenshot_png(const std::string& element) {
    return base64_decoded(
        command("GET", "/element/" + element + "/screenshot", "").as<std::string>());
  }
  // The browser's console messages since the last call: (level, message).
  std::vector<std::pair<std::string, std::string>> console() {
    std::vector<std::pair<std::string, std::string>> out;
    for (const YAML::Node& e : command("POST", "/se/log", "{\"type\":\"browser\"}"))
      out.emplace_back(e["level"].as<std::string>(), e["message"].as<std::string>());
    return out;
  }

 private:
  YAML::Node command(const std::string& method, const std::string& path, const std::string& body) {
    return request(method, "/session/" + session_ + path, body)["value"];
  }

  YAML::Node request(const std::string& method, const std::string& path, const std::string& body) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    if (fd < 0) throw std::runtime_error("socket failed");
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(port_));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
      ::close(fd);
      throw std::runtime_error("cannot connect to chromedriver");
    }
    const std::string message = method + " " + path +
                                " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n"
                                "Content-Type: application/json\r\nContent-Length: " +
                                std::to_string(body.size()) + "\r\n\r\n" + body;
    for (std::size_t sent = 0; sent < message.size();) {
      const ssize_t n = ::send(fd, message.data() + sent, message.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) {
        ::close(fd);
        throw std::runtime_error("cannot send to chromedriver");
      }
      sent += static_cast<std::size_t>(n);
    }
    // chromedriver keeps the connection open: the reply ends where its length says.
    timeval timeout{120, 0};
    ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
    std::string reply, headers, content;
    char buf[65536];
    for (;;) {
      const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
      if (n > 0) reply.append(buf, static_cast<std::size_t>(n));
      const std::size_t split = reply.find("\r\n\r\n");
      if (split != std::string::npos) {
        headers = reply.substr(0, split);
        std::transform(headers.begin(), headers.end(), headers.begin(),
                       [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        content = reply.substr(split + 4);
        if (const auto at = headers.find("content-length:"); at != std::string::npos) {
          if (content.size() >= std::stoul(headers.substr(at + 15))) break;
        } else if (headers.find("transfer-encoding: chunked") != std::string::npos) {
          if (content.size() >= 5 && content.compare(content.size() - 5, 5, "0\r\n\r\n") == 0)
            break;
        }
      }
      if (n <= 0) break;  // closed, or no reply within the timeout
    }
    ::close(fd);
    if (headers.empty()) throw std::runtime_error(method + " " + path + ": no reply");
    if (headers.find("transfer-encoding: chunked") != std::string::npos) {
      std::string joined;
      for (std::size_t at = 0;;) {
        const std::size_t eol = content.find("\r\n", at);
        if (eol == std::string::npos) break;
        const std::size_t size = std::stoul(content.substr(at, eol - at), nullptr, 16);
        if (size == 0) break;
        joined += content.substr(eol + 2, size);
        at = eol + 2 + size + 2;
      }
      content = std::move(joined);
    }
    const YAML::Node json = YAML::Load(content);
    const bool ok = headers.compare(9, 3, "200") == 0;
    if (!ok) {
      std::string error = json["value"] && json["value"]["message"]
                              ? json["value"]["message"].as<std::string>()
                              : headers;
      throw std::runtime_error(method + " " + path + ": " + error.substr(0, error.find('\n')));
    }
    return json;
  }

  static int free_port() {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof addr;
    ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
    const int port = ntohs(addr.sin_port);
    ::close(fd);
    return port;
  }

  ChildProcess driver_;
  int port_ = 0;
  std::string session_;
};

}  // namespace vantage::testing
