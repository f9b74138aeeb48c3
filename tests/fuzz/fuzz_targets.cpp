// Fuzz entry points (see fuzz_targets.hpp): each writes the bytes to a file and calls the same readers the CLI uses.
#include "fuzz_targets.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

#include <zlib.h>

#include "core/error.hpp"
#include "io/histogram_json.hpp"
#include "io/volume_reader.hpp"
#include "search/goal.hpp"
#include "tf/tf_table_file.hpp"
#include "tf/transfer_function.hpp"

namespace vh::fuzz {

const std::vector<Target>& targets() {
    static const std::vector<Target> all = {
        {"nrrd", ".nrrd"},      {"metaimage", ".mha"}, {"nifti", ".nii"},    {"nifti_gz", ".nii.gz"},
        {"tf", ".tf.json"},     {"histogram", ".json"},
        // The newer readers: VTK XML ImageData and legacy VTK, NIfTI-2 (seeded with NIfTI-2 headers), and the
        // TF importers told by content (XML: Inviwo, Voreen, Slicer presets; text: ImageVis3D .1dt, Slicer .vp).
        {"vti", ".vti"},        {"vtk", ".vtk"},       {"nifti2", ".nii"},   {"tf_xml", ".xml"},
        {"tf_1dt", ".1dt"},     {"tf_vp", ".vp"}};
    return all;
}

const Target& target(const std::string& name) {
    for (const Target& t : targets())
        if (name == t.name) return t;
    throw std::invalid_argument("unknown fuzz target " + name);
}

const std::string& scratch_dir() {
    static const std::string dir = [] {
        const char* base = std::getenv("TMPDIR");
        std::string templ = std::string(base && *base ? base : "/tmp") + "/vishist-fuzz-XXXXXX";
        if (!::mkdtemp(templ.data())) throw std::runtime_error("cannot create a scratch folder");
        return templ;
    }();
    return dir;
}

namespace {

std::string gzip(const std::uint8_t* data, std::size_t size) {
    z_stream zs{};
    if (deflateInit2(&zs, 6, Z_DEFLATED, 16 + MAX_WBITS, 8, Z_DEFAULT_STRATEGY) != Z_OK) throw std::runtime_error("zlib");
    std::string out(deflateBound(&zs, static_cast<uLong>(size)), '\0');
    zs.next_in = const_cast<Bytef*>(data);
    zs.avail_in = static_cast<uInt>(size);
    zs.next_out = reinterpret_cast<Bytef*>(out.data());
    zs.avail_out = static_cast<uInt>(out.size());
    const int ret = deflate(&zs, Z_FINISH);
    out.resize(zs.total_out);
    deflateEnd(&zs);
    if (ret != Z_STREAM_END) throw std::runtime_error("zlib deflate");
    return out;
}

void write_bytes(const std::string& path, const char* data, std::size_t size) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(data, static_cast<std::streamsize>(size));
    if (!out) throw std::runtime_error("cannot write the fuzz input to " + path);
}

}  // namespace

Outcome run_target(const Target& t, const std::uint8_t* data, std::size_t size) {
    const std::string path = scratch_dir() + "/input" + t.extension;
    const std::string name = t.name;
    if (name == "nifti_gz") {
        const std::string packed = gzip(data, size);
        write_bytes(path, packed.data(), packed.size());
    } else {
        write_bytes(path, reinterpret_cast<const char*>(data), size);
    }
    Outcome outcome;
    try {
        if (name == "nrrd" || name == "metaimage" || name == "nifti" || name == "nifti_gz" || name == "vti" ||
            name == "vtk" || name == "nifti2") {
            const Volume v = read_volume(path);
            (void)v.min_max();
        } else if (name == "tf" || name == "tf_xml" || name == "tf_1dt" || name == "tf_vp") {
            const TfTable table = read_tf_table_file(path, 256, 0.0, 1.0);
            (void)table;
        } else if (name == "histogram") {
            bool any = false;
            std::string first_error;
            try {
                const HistogramRun run = read_histogram_json(path);
                (void)to_json(run).dump();
                any = true;
            } catch (const Error& e) {
                first_error = e.what();
            }
            try {
                const GoalFile goal = read_goal_file(path);
                (void)to_json(goal).dump();
                any = true;
            } catch (const Error& e) {
                if (first_error.empty()) first_error = e.what();
            }
            if (!any) throw InputError(path, first_error.substr(first_error.find(": ") + 2));
        }
        outcome.accepted = true;
    } catch (const Error& e) {
        outcome.error = e.what();
    }
    return outcome;
}

std::string check_outcome(const Outcome& outcome, const std::string& path_prefix) {
    if (outcome.accepted) return {};
    if (outcome.error.find('\n') != std::string::npos) return "the error is more than one line: " + outcome.error;
    if (outcome.error.rfind(path_prefix, 0) != 0) return "the error does not start with the file's path: " + outcome.error;
    if (outcome.error.size() > 2000) return "the error is longer than 2000 characters";
    return {};
}

}  // namespace vh::fuzz
