# Parameters of thaault null)
sample_rate_hz: 18446744073709551616  # [H