// SHA-256 against the published FIPS 180-2 examples (Appendix B) and the well-known empty-message
// digest; the file variant against the same bytes.
#include "io/sha256.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "model/common/errors.hpp"

using railflex::io::sha256_file;
using railflex::io::sha256_hex;

TEST_CASE("sha256: FIPS 180-2 test vectors", "[io][sha256]") {
  CHECK(sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  // FIPS 180-2 B.1 (one block) and B.2 (two blocks: the padding spills over).
  CHECK(sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  // FIPS 180-2 B.3: one million 'a' (many blocks, length > 2^23 bits).
  CHECK(sha256_hex(std::string(1000000, 'a')) ==
        "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST_CASE("sha256: a file hashes as its bytes, a missing file is an input error", "[io][sha256]") {
  const auto p = std::filesystem::temp_directory_path() / "sha256_test.bin";
  // 1,000,000 'a' written in a file larger than the 64 KiB read buffer.
  {
    std::ofstream out(p, std::ios::binary);
    out << std::string(1000000, 'a');
  }
  CHECK(sha256_file(p) == "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  CHECK_THROWS_AS(sha256_file(p.string() + ".missing"), railflex::InputError);
}
