"""Ball-arithmetic certificates: where no jump can occur."""
