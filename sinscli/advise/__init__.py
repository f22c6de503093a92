"""Which integration method and gyro rate meet a drift budget: predicted from the
closed-form drift laws, with costs from a benchmark table, checked by simulation."""
