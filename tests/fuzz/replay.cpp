// Replays a fuzz target's committed corpus (every file of the folders given)
// through LLVMFuzzerTestOneInput: a normal build runs it in `meson test`, so
// every input the fuzzer found interesting is re-checked on every build.
#include <dirent.h>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size);

int main(int argc, char **argv)
{
    std::size_t files = 0;
    for (int a = 1; a < argc; ++a) {
        DIR *dir = opendir(argv[a]);
        if (!dir) {
            std::fprintf(stderr, "cannot open corpus folder %s\n", argv[a]);
            return 1;
        }
        while (dirent *entry = readdir(dir)) {
            if (entry->d_name[0] == '.')
                continue;
            const std::string path = std::string(argv[a]) + "/" + entry->d_name;
            FILE *f = std::fopen(path.c_str(), "rb");
            if (!f)
                continue;
            std::vector<std::uint8_t> bytes;
            int c;
            while ((c = std::fgetc(f)) != EOF)
                bytes.push_back(static_cast<std::uint8_t>(c));
            std::fclose(f);
            LLVMFuzzerTestOneInput(bytes.data(), bytes.size());
            ++files;
        }
        closedir(dir);
    }
    std::printf("replayed %zu corpus files\n", files);
    return files > 0 ? 0 : 1;
}
