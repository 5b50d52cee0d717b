"""The airplane and its equations: parameters, inputs, (A1)-(A7), the PSS polynomial, Eq. (17)."""
