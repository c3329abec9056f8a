#pragma once
// A text file that grows line by line while a run goes (history.csv): each append reaches the
// kernel before it returns, so a killed process keeps every line appended so far.
#include <filesystem>
#include <string>

namespace flexmem::io {

class AppendFile {
 public:
  explicit AppendFile(std::filesystem::path path);  // opens an existing file; throws flexmem::Error naming it
  ~AppendFile();
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;

  // Throws flexmem::Error naming the file and the system error if not all of `text` was written.
  void append(const std::string& text);

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

}  // namespace flexmem::io
