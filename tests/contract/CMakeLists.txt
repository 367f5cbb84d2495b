# contract tests: see contract.sh
