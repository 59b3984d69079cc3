#include "paper.hpp"

namespace bench {

const std::vector<PaperTable1Row>& paper_table1() {
    static const std::vector<PaperTable1Row> rows{{32, 2.7, 0.21, 0.4},
                                                  {64, 2.75, 0.27, 1.04},
                                                  {128, 2.85, 0.34, 3.61},
                                                  {256, 3.17, 0.62, 14.1},
                                                  {512, 4.23, 1.62, 56.227}};
    return rows;
}

const std::vector<PaperVariantRow>& paper_table2() {
    static const std::vector<PaperVariantRow> rows{
        {1, 0.77, 5.05, 12.17, 13.84},    {2, 1.52, 10.03, 14.05, 17.26},
        {4, 2.88, 19.96, 18.14, 22.99},   {8, 5.46, 40.20, 25.86, 38.68},
        {16, 11.58, 88.52, 42.54, 61.82}, {32, 24.66, 229.60, 72.45, 114.71}};
    return rows;
}

const std::vector<PaperVariantRow>& paper_table3() {
    static const std::vector<PaperVariantRow> rows{{8, 1.03, 1.39, 0.95, 1.18},
                                                   {16, 1.88, 5.77, 3.36, 4.57},
                                                   {32, 5.65, 40.35, 25.99, 38.95},
                                                   {64, 34.48, 312.28, 116.79, 119.34}};
    return rows;
}

double paper_value(const PaperVariantRow& row, const std::string& variant) {
    if (variant == "graphics-gather") return row.gs_gather;
    if (variant == "graphics-scatter") return row.gs_scatter;
    if (variant == "compute-gather") return row.cs_gather;
    if (variant == "compute-scatter") return row.cs_scatter;
    return 0.0;
}

}  // namespace bench
