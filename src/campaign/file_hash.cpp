// The SHA-256 of a campaign or tune file, its identity in resume.json and
// summary.json (OpenSSL's libcrypto).
#include <fmt/format.h>
#include <openssl/evp.h>

#include <stdexcept>

#include "biped/campaign/campaign.hpp"
#include "biped/io/yaml_read.hpp"

namespace biped::campaign {

std::string sha256_hex(const std::string& data) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  if (EVP_Digest(data.data(), data.size(), digest, &n, EVP_sha256(), nullptr) != 1)
    throw std::runtime_error("sha256: libcrypto's EVP_Digest failed");
  std::string hex;
  for (unsigned int i = 0; i < n; ++i) hex += fmt::format("{:02x}", digest[i]);
  return hex;
}

// The file as every input is read (io::read_input_file: a regular file of at most
// 1 MiB, else a ScenarioError naming it), so a device or a pipe is refused at once.
std::string file_sha256(const std::filesystem::path& path) { return sha256_hex(io::read_input_file(path)); }

}  // namespace biped::campaign
