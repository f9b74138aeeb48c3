// Exception types: every error names what failed (file, OpenCL call, option) so main can print one line.
#pragma once
#include <stdexcept>
#include <string>

namespace vh {

// Base of every error vishist reports to the user.
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// A bad input file: the message starts with the file's path.
class InputError : public Error {
public:
    InputError(const std::string& path, const std::string& problem)
        : Error(path + ": " + problem), path_(path) {}
    const std::string& path() const noexcept { return path_; }

private:
    std::string path_;
};

// A bad option or argument given on the command line or through the API.
class UsageError : public Error {
public:
    using Error::Error;
};

}  // namespace vh
