// The text-reader fuzz target exercises the tool's text parser alone: it is
// built without the library, so the bag branch of read_recording() is
// stubbed out here (bags have fuzz targets of their own: fuzz_mcap,
// fuzz_rosbag1, fuzz_msg_decode).
#include "bag_input.hpp"

namespace gyrf_tool {

bool is_bag_path(const std::string &) { return false; }

Recording read_bag_recording(const std::string &path, const std::string &, double, const BagChoice &)
{
    throw InputError(path + ": bags are not read by this build");
}

} // namespace gyrf_tool
