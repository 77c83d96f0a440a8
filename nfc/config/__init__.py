"""The files a user writes: scenarios, parametric maneuvers, sweep files, the ledger of draws and evaluation files."""
