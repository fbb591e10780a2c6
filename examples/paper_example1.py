"""The paper's Example 1 (Sec. 6.1) through MovingCantileverBeam.fmu.

Writes the analogues of the paper's Figures 2-4 and 8 into out/ and prints the table of the
paper's reported figures against ours. Options: --fd (the paper's finite differences at
1/600 m instead of the default high-order finite elements), --quick (coarser sampling).

    python examples/paper_example1.py [--fd] [--quick]
"""

import sys

import paper

if __name__ == "__main__":
    paper.run(1, sys.argv[1:])
