"""The checked cell, its moves and their limits: plain data the core receives."""
