#include "biped/support/text_file.hpp"

#include <filesystem>
#include <fstream>
#include <system_error>

namespace biped {

namespace {

const char* kindText(std::filesystem::file_type t) {
  switch (t) {
    case std::filesystem::file_type::directory: return "a directory";
    case std::filesystem::file_type::fifo: return "a FIFO (named pipe)";
    case std::filesystem::file_type::character: return "a character device";
    case std::filesystem::file_type::block: return "a block device";
    case std::filesystem::file_type::socket: return "a socket";
    default: return "not a regular file";
  }
}

std::string sizeText(std::size_t bytes) {
  return bytes >= (std::size_t{1} << 20) ? std::to_string(bytes >> 20) + " MiB" : std::to_string(bytes) + " bytes";
}

}  // namespace

std::optional<std::string> readTextFile(const std::string& path, std::size_t max_bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);  // follows symlinks; never opens (a FIFO would block)
  if (ec || st.type() == fs::file_type::not_found) return std::nullopt;
  if (st.type() != fs::file_type::regular)
    throw TextFileError(path + ": is " + std::string(kindText(st.type())) + "; only regular files are read");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > max_bytes)
    throw TextFileError(path + ": " + std::to_string(size) + " bytes is above the limit of " + sizeText(max_bytes) +
                        " for this file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::string text;
  text.resize(ec ? 0 : static_cast<std::size_t>(size));
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  // A file that grew since the size was read: the rest, still within the limit.
  char buffer[65536];
  while (in) {
    in.read(buffer, sizeof buffer);
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_bytes)
      throw TextFileError(path + ": more than " + sizeText(max_bytes) + ", the limit for this file");
  }
  return text;
}

std::optional<std::string> readConfigurationFile(const std::string& path) {
  return readTextFile(path, kMaxConfigurationFileBytes);
}

}  // namespace biped
