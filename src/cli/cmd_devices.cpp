// `vishist devices`: lists the OpenCL platforms and devices.
#include <cstdio>

#include "cl/cl_runtime.hpp"
#include "cli/commands.hpp"
#include "core/error.hpp"

namespace vh::cli {

void add_devices_command(CLI::App& app) {
    CLI::App* cmd = app.add_subcommand("devices", "List the OpenCL devices");
    cmd->callback([] {
        const auto devices = list_devices();
        if (devices.empty()) throw Error("no OpenCL device found (install an OpenCL driver, e.g. pocl-opencl-icd)");
        for (std::size_t i = 0; i < devices.size(); ++i) {
            const DeviceInfo& d = devices[i];
            std::printf("%zu: %s: %s [%s, %d compute units, %.1f GiB, local %llu KiB, fp64 %s, int64 atomics %s] %s\n", i,
                        d.platform.c_str(), d.name.c_str(), d.type.c_str(), d.compute_units,
                        d.global_memory / double(1 << 30), static_cast<unsigned long long>(d.local_memory / 1024),
                        d.fp64 ? "yes" : "no", d.int64_atomics ? "yes" : "no", d.version.c_str());
        }
    });
}

}  // namespace vh::cli
