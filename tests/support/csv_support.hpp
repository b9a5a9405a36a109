#pragma once
// The CSV files a run writes (stats.csv, inspect.csv, compare.csv), read as named columns.
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace sph::test {

struct Table {
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;  ///< the data rows (the header is not one)
    /// The index of column `name` (a test failure, and 0, if there is none).
    [[nodiscard]] std::size_t col(const std::string& name) const {
        for (std::size_t k = 0; k < header.size(); ++k)
            if (header[k] == name) return k;
        ADD_FAILURE() << "no column " << name;
        return 0;
    }
    /// Lines of the file, the header included.
    [[nodiscard]] std::size_t lines() const { return rows.size() + 1; }
    /// The number in column `name` of the file's line `fileRow` (the header is line 0).
    [[nodiscard]] double cell(std::size_t fileRow, const std::string& name) const { return std::stod(rows.at(fileRow - 1).at(col(name))); }
};

inline std::vector<std::string> splitCsv(const std::string& line) {
    std::vector<std::string> cells;
    for (std::size_t b = 0;;) {
        const auto e = line.find(',', b);
        cells.push_back(line.substr(b, e == std::string::npos ? std::string::npos : e - b));
        if (e == std::string::npos) break;
        b = e + 1;
    }
    return cells;
}

inline Table readCsv(const std::filesystem::path& file) {
    Table t;
    std::ifstream in(file);
    std::string line;
    std::getline(in, line);
    t.header = splitCsv(line);
    while (std::getline(in, line)) t.rows.push_back(splitCsv(line));
    return t;
}

}  // namespace sph::test
