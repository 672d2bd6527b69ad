# Core libraries whose Params structs the loaders in src/ fill. Add yours here.
