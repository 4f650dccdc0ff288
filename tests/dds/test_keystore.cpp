// The keystore's files (common/dds keystore.hpp): private keys are born 0600 and a re-issued key
// never lands in the file of the key it replaces. No DDS traffic.
#include "herd/dds/keystore.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace herd::dds {
namespace {

namespace fs = std::filesystem;

std::string fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(HERD_TEST_RUNS) / name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  return dir.string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

mode_t mode_of(const std::string& path) {
  struct stat st {};
  EXPECT_EQ(::stat(path.c_str(), &st), 0) << path;
  return st.st_mode & 07777;
}

const std::vector<Grant> kGrants{{"world", {"herd/scenario"}, {"herd/hello"}}, {"sheep-1", {"herd/hello"}, {}}};

// With umask 000 every file this process makes without a mode of its own is 0666.
TEST(Keystore, PrivateKeysAre0600UnderAPermissiveUmask) {
  const std::string dir = fresh_dir("keys_umask");
  const mode_t old = ::umask(0);
  make_keystore(dir, kGrants);
  ::umask(old);
  for (const std::string& key : {dir + "/private/identity_ca.key.pem", dir + "/private/permissions_ca.key.pem",
                                dir + "/world/key.pem", dir + "/sheep-1/key.pem"})
    EXPECT_EQ(mode_of(key), 0600u) << key;
  EXPECT_EQ(mode_of(dir + "/private"), 0700u);
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    EXPECT_EQ(entry.path().extension() == ".tmp", false) << entry.path() << " left behind";
}

// The old key file was readable by all (a copy, a careless chmod): another user may hold it open
// or linked. Writing the new key into it (truncate, write, chmod) would show that user the new
// key; a new file renamed into place never does.
TEST(Keystore, AReissuedKeyNeverLandsInTheFileOfTheOldOne) {
  const std::string dir = fresh_dir("keys_reissue");
  make_keystore(dir, kGrants);
  const std::string key = dir + "/sheep-1/key.pem", seen = dir + "/seen_by_others.pem";
  ASSERT_EQ(::chmod(key.c_str(), 0644), 0);
  ASSERT_EQ(::link(key.c_str(), seen.c_str()), 0);
  const std::string old_key = slurp(key);
  issue_identity(dir, kGrants[1]);
  const std::string new_key = slurp(key);
  ASSERT_NE(new_key, old_key) << "issue_identity did not make a new key";
  EXPECT_EQ(slurp(seen), old_key) << "the new key was written into the world-readable file of the old one";
  EXPECT_EQ(mode_of(key), 0600u);
}

}  // namespace
}  // namespace herd::dds
